# Determinism across machines (docs/design.md §7): a result must be the same bits whichever
# x86-64 machine built or ran the worker. Some compiler flags change how doubles round: fast-math
# reassociates, and instruction sets with fused multiply-adds let GCC fuse despite
# -ffp-contract=off (GCC 12 emitted vfmsubadd in the disk-pair kernel built for AVX-512, and the
# forces differed in their last bits: Dem.EveryDiskPairKernelGivesTheSameBits). A build given
# such a flag is refused at configure time, naming the flag and the variable it came from, rather
# than producing archives that do not re-simulate elsewhere. LONGJUMP_ALLOW_NONPORTABLE_FLAGS=ON
# accepts them, for experiments whose results are not to be compared with other builds'.
option(LONGJUMP_ALLOW_NONPORTABLE_FLAGS
  "Accept compiler flags that change floating-point results across machines" OFF)

# Accepted -march values: the x86-64 baseline and v2 (SSE4.2, no FMA); every other target
# (native, x86-64-v3 and up, a named processor) may enable FMA or AVX-512.
set(_longjump_nonportable_flag_regex
  "(^|[ \t])(-march=(x86-64-v[3-9]|[^x \t][^ \t]*|x[^8][^ \t]*)|-mfma|-mfma4|-mavx512[^ \t]*|-ffast-math|-Ofast|-funsafe-math-optimizations|-fassociative-math|-freciprocal-math|-ffp-contract=(fast|on))([ \t]|$)")

function(longjump_refuse_nonportable_flags)
  if(LONGJUMP_ALLOW_NONPORTABLE_FLAGS)
    return()
  endif()
  set(variables CMAKE_CXX_FLAGS)
  foreach(config DEBUG RELEASE RELWITHDEBINFO MINSIZEREL ${CMAKE_BUILD_TYPE})
    string(TOUPPER "${config}" config)
    list(APPEND variables CMAKE_CXX_FLAGS_${config})
  endforeach()
  list(REMOVE_DUPLICATES variables)
  foreach(variable IN LISTS variables)
    if("${${variable}}" MATCHES "${_longjump_nonportable_flag_regex}")
      string(STRIP "${CMAKE_MATCH_0}" flag)
      message(FATAL_ERROR
        "${variable} holds ${flag}, which can change how doubles round, so this build's results "
        "would not match other machines' bit for bit (docs/design.md §7). Remove it (it may come "
        "from the CXXFLAGS environment variable of the first configure: start from a fresh build "
        "directory), or configure with -DLONGJUMP_ALLOW_NONPORTABLE_FLAGS=ON to accept results "
        "that only this build reproduces. Allowed -march values: x86-64, x86-64-v2.")
    endif()
  endforeach()
endfunction()
