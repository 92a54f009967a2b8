# ACSMESH_SANITIZE=ON instruments everything we compile with ASan + UBSan; UB aborts the test.
if(ACSMESH_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined
                      -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
