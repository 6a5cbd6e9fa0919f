# drivers/: sensor drivers behind the platform's ImuSource / CameraSource (docs/drivers.md), one
# folder each; a new driver adds its line here.
add_subdirectory(can)
add_subdirectory(common)
add_subdirectory(euroc)
add_subdirectory(spi)
add_subdirectory(v4l2)
