# lithoscan_warnings(target): the project's warning set, applied to our own targets only
# (third-party headers come in as SYSTEM includes and stay quiet).
function(lithoscan_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow=local
                         -Wnon-virtual-dtor -Wcast-align -Woverloaded-virtual -Wno-unused-parameter)
endfunction()
