# Writes OUT, a C++ file defining generator_build_id(): the sha256 over FILES (their paths
# relative to ROOT and their contents, in sorted order) and EXTRA. The kernel cache keys its
# entries by it, so a cached library is reused only by a build of the same generator.
# FILES is '|'-separated (a ';' would split the argument of the custom command).
string(REPLACE "|" ";" files "${FILES}")
list(SORT files)
set(digest "${EXTRA}\n")
foreach(f ${files})
  file(RELATIVE_PATH name ${ROOT} ${f})
  file(SHA256 ${f} hash)
  string(APPEND digest "${name} ${hash}\n")
endforeach()
string(SHA256 id "${digest}")
file(WRITE ${OUT}.tmp "// Written by generator/build_id.cmake. Do not edit.\n#include \"version.hpp\"\n"
     "namespace dhgen {\nconst char* generator_build_id() { return \"${id}\"; }\n}  // namespace dhgen\n")
file(RENAME ${OUT}.tmp ${OUT})
