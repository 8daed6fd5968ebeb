# Licensed under the Apache License, Version 2.0 (LICENSE).
#
# One manual page from the program's own --help (and each sub-command's), with help2man, so the
# page and --help cannot disagree. Script mode, run by the `manpages` target (packaging/CMakeLists.txt):
#   cmake -DPROGRAM=<wrapper named like the program> -DNAME=<one-line description>
#         -DSUBCOMMANDS=<a;b;...> -DSECTIONS=<help2man include file: FILES, SEE ALSO> -DEPOCH=<s>
#         -DOUT=<page.1.gz> -P manpage.cmake
# The wrapper runs the target (through the cross-compiling emulator in a cross build).
# SOURCE_DATE_EPOCH (the changelog's date) makes the page's date, and so the package, reproducible.
cmake_minimum_required(VERSION 3.19)
foreach(v PROGRAM NAME OUT EPOCH)
  if(NOT DEFINED ${v})
    message(FATAL_ERROR "manpage.cmake: -D${v}= is required")
  endif()
endforeach()

# roff-safe verbatim text: backslashes escaped, no line starting with a control character.
function(roff_verbatim text out)
  string(REPLACE "\\" "\\e" text "${text}")
  set(text "\n${text}")
  string(REPLACE "\n." "\n\\&." text "${text}")
  string(REPLACE "\n'" "\n\\&'" text "${text}")
  string(SUBSTRING "${text}" 1 -1 text)
  set(${out} "${text}" PARENT_SCOPE)
endfunction()

get_filename_component(prog_name "${PROGRAM}" NAME)
set(include "${OUT}.h2m")
file(WRITE "${include}" "")
if(SUBCOMMANDS)
  file(APPEND "${include}" "[SUB-COMMANDS]\nEach sub-command has its own options (\\fB${prog_name} \\fISUB-COMMAND\\fB --help\\fR):\n")
  foreach(sub IN LISTS SUBCOMMANDS)
    execute_process(COMMAND "${PROGRAM}" ${sub} --help OUTPUT_VARIABLE help RESULT_VARIABLE rc ERROR_VARIABLE err)
    if(NOT rc EQUAL 0)
      message(FATAL_ERROR "manpage.cmake: ${prog_name} ${sub} --help failed (${rc}): ${err}")
    endif()
    roff_verbatim("${help}" help)
    file(APPEND "${include}" ".SS ${sub}\n.nf\n${help}.fi\n")
  endforeach()
endif()
if(SECTIONS)
  file(READ "${SECTIONS}" sections)
  file(APPEND "${include}" "${sections}")
endif()

set(ENV{SOURCE_DATE_EPOCH} "${EPOCH}")
string(REGEX REPLACE "\\.gz$" "" page "${OUT}")
execute_process(COMMAND help2man --no-info --no-discard-stderr --section=1 "--name=${NAME}" "--include=${include}"
                        "--output=${page}" "${PROGRAM}"
                RESULT_VARIABLE rc ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "manpage.cmake: help2man ${prog_name} failed (${rc}): ${err}")
endif()
# gzip -9n: maximum compression and no name or time stamp in the header (lintian, reproducibility).
execute_process(COMMAND gzip -9nf "${page}" RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "manpage.cmake: gzip ${page} failed")
endif()
