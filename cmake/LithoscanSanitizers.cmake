# LITHOSCAN_SANITIZE=ON builds everything with ASan and UBSan (tests then catch memory faults).
if(LITHOSCAN_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
