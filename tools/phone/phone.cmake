# tools/phone/phone.cmake: the phone bridge of puppet-view (issue 12), included by
# tools/view.cmake.
#
#   pp_phone_proto   messages, limits, counters, clock sync, timeline (pure; unit-tested)
#   pp_phone_record  the live session as a trace puppet-run replays exactly (needs pp_trace)
#   pp_phone_server  HTTPS + WSS (libwebsockets), certificate (OpenSSL), QR (libqrencode)
pkg_check_modules(LWS IMPORTED_TARGET libwebsockets)
pkg_check_modules(QRENCODE IMPORTED_TARGET libqrencode)
pkg_check_modules(OPENSSL IMPORTED_TARGET openssl)

add_library(pp_phone_proto STATIC ${CMAKE_SOURCE_DIR}/tools/phone/pp_phone_proto.c)
target_include_directories(pp_phone_proto PUBLIC ${CMAKE_SOURCE_DIR}/tools/phone)
target_link_libraries(pp_phone_proto PUBLIC pp_runtime)

add_executable(test_phone_proto ${CMAKE_SOURCE_DIR}/tests/tools/phone/test_phone_proto.c)
target_link_libraries(test_phone_proto PRIVATE pp_phone_proto pp_testsupport)
add_test(NAME tools/phone/proto COMMAND test_phone_proto)
set_tests_properties(tools/phone/proto PROPERTIES TIMEOUT 300)

if(TARGET pp_character)
  add_library(pp_phone_record STATIC ${CMAKE_SOURCE_DIR}/tools/phone/pp_phone_record.c)
  target_include_directories(pp_phone_record PUBLIC ${CMAKE_SOURCE_DIR}/tools/phone)
  target_link_libraries(pp_phone_record PUBLIC pp_character)
  add_executable(test_phone_record ${CMAKE_SOURCE_DIR}/tests/tools/phone/test_phone_record.c)
  target_link_libraries(test_phone_record PRIVATE pp_phone_record pp_testsupport)
  add_test(NAME tools/phone/record COMMAND test_phone_record)
  set_tests_properties(tools/phone/record PROPERTIES TIMEOUT 300)
endif()

if(LWS_FOUND AND QRENCODE_FOUND AND OPENSSL_FOUND AND TARGET pp_phone_record)
  add_library(pp_phone_server STATIC ${CMAKE_SOURCE_DIR}/tools/phone/pp_phone_server.c)
  target_include_directories(pp_phone_server PUBLIC ${CMAKE_SOURCE_DIR}/tools/phone)
  target_link_libraries(pp_phone_server PUBLIC pp_phone_proto pp_phone_record
    PkgConfig::LWS PkgConfig::QRENCODE PkgConfig::OPENSSL)
else()
  message(STATUS "puppet-view: libwebsockets, libqrencode or OpenSSL not found; no --phone")
endif()
