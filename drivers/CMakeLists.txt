# drivers/: sensor drivers (camera, IMU, CAN) will be added here.
# Intentionally empty for now so that the top-level project configures.
