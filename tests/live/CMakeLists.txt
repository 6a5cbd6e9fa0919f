# apps/live: plv_live's configuration reader and ASL recorder (built only with the apps).
if(NOT TARGET plv_live_lib)
  return()
endif()
plv_add_test(test_live SOURCES test_live.cpp LIBS plv_live_lib TIMEOUT 120)
