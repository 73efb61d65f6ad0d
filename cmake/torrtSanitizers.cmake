# TORRT_SANITIZE=ON builds everything with AddressSanitizer and UndefinedBehaviorSanitizer.
if(TORRT_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    # GCC's flow analysis under ASan reports -Wmaybe-uninitialized inside libstdc++ (<regex>'s
    # std::function states) that the same code does not get without it; the warning stays on,
    # and an error, in every other build.
    add_compile_options(-Wno-maybe-uninitialized)
  endif()
  # Eigen assumes malloc is not 16-byte aligned under ASan and switches to its hand-made aligned
  # allocator, while the (uninstrumented) PCL and Ceres libraries use plain malloc: memory that
  # crosses the boundary would be freed the wrong way. glibc's and ASan's malloc are 16-byte
  # aligned on x86_64, so keep Eigen's normal mode.
  add_compile_definitions(EIGEN_MALLOC_ALREADY_ALIGNED=1)
endif()
