# Tests of core/acquisition: one executable per source file.
foreach(name cobs crc32 hub_protocol transport grbl_client)
  lithoscan_unit_test(test_acquisition_${name} SOURCES test_${name}.cpp LIBS lithoscan_acquisition)
endforeach()
