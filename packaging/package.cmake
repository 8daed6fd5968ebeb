# Licensed under the Apache License, Version 2.0 (LICENSE).
#
# The Debian package (`cpack -G DEB` in a build configured by scripts/build-deb): what it holds
# beyond the programs and the unit, and its control fields. Included by the top CMakeLists.txt
# after the programs' targets exist. Lintian-clean on amd64 and arm64 (tests/deploy/deb_lintian_test.sh).

# The maintainer, in the package and in debian/changelog's trailer. Set your organisation's
# address when you build a package for a mission.
set(ORIENTD_DEB_MAINTAINER "orientd developers <orientd-maintainers@lists.orientd.org>"
    CACHE STRING "Maintainer field of the .deb")
option(ORIENTD_MANPAGES "Generate and install the manual pages (help2man; scripts/build-deb turns it on)" OFF)

# The changelog is Debian's format (a native package: usr/share/doc/orientd/changelog.gz); its
# newest entry must be this version, and its date fixes the man pages' date.
file(STRINGS "${PROJECT_SOURCE_DIR}/packaging/changelog" changelog_top LIMIT_COUNT 1)
if(NOT changelog_top MATCHES "^orientd \\(${PROJECT_VERSION}\\) ")
  message(FATAL_ERROR "packaging/changelog starts with '${changelog_top}': its newest entry must be version ${PROJECT_VERSION}")
endif()
file(STRINGS "${PROJECT_SOURCE_DIR}/packaging/changelog" changelog_dates REGEX "^ -- .*  ")
list(GET changelog_dates 0 changelog_trailer)
string(REGEX REPLACE "^ -- .*  " "" changelog_date "${changelog_trailer}")
execute_process(COMMAND date -d "${changelog_date}" +%s OUTPUT_VARIABLE changelog_epoch OUTPUT_STRIP_TRAILING_WHITESPACE
                RESULT_VARIABLE date_rc)
if(NOT date_rc EQUAL 0)
  message(FATAL_ERROR "packaging/changelog: cannot read the date '${changelog_date}'")
endif()

set(pkg_dir "${CMAKE_BINARY_DIR}/packaging")
add_custom_command(OUTPUT "${pkg_dir}/changelog.gz"
                   COMMAND ${CMAKE_COMMAND} -E make_directory "${pkg_dir}"
                   COMMAND sh -c "gzip -9nc '${PROJECT_SOURCE_DIR}/packaging/changelog' > '${pkg_dir}/changelog.gz'"
                   DEPENDS "${PROJECT_SOURCE_DIR}/packaging/changelog" VERBATIM)
add_custom_target(package_changelog ALL DEPENDS "${pkg_dir}/changelog.gz")
install(FILES "${pkg_dir}/changelog.gz" packaging/copyright DESTINATION ${CMAKE_INSTALL_DOCDIR})

if(ORIENTD_MANPAGES)
  find_program(HELP2MAN help2man REQUIRED)
  set(see_also_docs ".BR orientd (1),\n.BR orientd-sim (1),\n.BR orientd-eval (1);\n.br\nthe documents in \\fI/usr/share/doc/orientd\\fR:\nruntime.md (threads and timing), config.md (every key), can-interface.md and orientd.dbc (the CAN sets),\ntracker-protocol.md, adc-ads8688.md, systemd.md, board-bringup.md.")
  set(pages)
  # target, one-line description, sub-commands, FILES section
  function(orientd_manpage target name subcommands files)
    # A wrapper with the program's own name (help2man names the page after it) that runs the
    # target, through the emulator in a cross build.
    set(wrapper "${pkg_dir}/bin/${target}")
    string(JOIN " " emulator ${CMAKE_CROSSCOMPILING_EMULATOR})
    file(GENERATE OUTPUT "${wrapper}" CONTENT "#!/bin/sh\nexec ${emulator} '$<TARGET_FILE:${target}>' \"$@\"\n"
         FILE_PERMISSIONS OWNER_READ OWNER_WRITE OWNER_EXECUTE GROUP_READ GROUP_EXECUTE WORLD_READ WORLD_EXECUTE)
    # The page's fixed sections, in help2man's include format (a file: make cannot pass newlines).
    set(sections "${pkg_dir}/man/${target}.sections.h2m")
    set(text "")
    if(files)
      string(APPEND text "[FILES]\n${files}\n")
    endif()
    string(APPEND text "[SEE ALSO]\n${see_also_docs}\n")
    file(WRITE "${sections}" "${text}")
    set(out "${pkg_dir}/man/${target}.1.gz")
    add_custom_command(OUTPUT "${out}"
                       COMMAND ${CMAKE_COMMAND} "-DPROGRAM=${wrapper}" "-DNAME=${name}" "-DSUBCOMMANDS=${subcommands}"
                               "-DSECTIONS=${sections}" "-DEPOCH=${changelog_epoch}" "-DOUT=${out}"
                               -P "${PROJECT_SOURCE_DIR}/packaging/manpage.cmake"
                       DEPENDS ${target} "${sections}" "${PROJECT_SOURCE_DIR}/packaging/manpage.cmake" "${PROJECT_SOURCE_DIR}/packaging/changelog"
                       VERBATIM)
    set(pages ${pages} "${out}" PARENT_SCOPE)
  endfunction()
  orientd_manpage(orientd "real-time star-tracker and rate-sensor attitude daemon"
                  "run;latency;status;can-decode;feed-trackers;can-command;replay;check-config;config-doc"
                  ".TP\n.I /etc/orientd/orientd.toml\nthe service's configuration (conffile; \\fBorientd check-config\\fR validates it)\n.TP\n.I /etc/orientd/default.toml\nthe built-in simulated sensors\n.TP\n.I /var/lib/orientd/\nthe saved calibration (rate-sensor offsets and scales, tracker mounting)\n.TP\n.I /lib/systemd/system/orientd.service\nthe unit")
  orientd_manpage(orientd-sim "truth and sensor simulator for orientd" "" "")
  orientd_manpage(orientd-eval "attitude and rate errors of orientd's output against the simulated truth" "" "")
  add_custom_target(manpages ALL DEPENDS ${pages})
  install(FILES ${pages} DESTINATION ${CMAKE_INSTALL_MANDIR}/man1)
endif()

set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME orientd)
set(CPACK_PACKAGE_VENDOR "orientd developers")
set(CPACK_PACKAGE_CONTACT "${ORIENTD_DEB_MAINTAINER}")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "star-tracker and rate-sensor attitude daemon (real time, CAN output)")
# The extended description (CPack puts the summary above it as the synopsis and indents each
# line): lines under 80 columns (Debian policy 5.6.13).
set(CPACK_DEBIAN_PACKAGE_DESCRIPTION "orientd fuses two star trackers and three MEMS rate sensors into a
spacecraft's attitude and angular rate, and sends them to the flight
computer over CAN ten times a second, time-tagged to the moment of sending.
It runs as a systemd service with real-time threads, calibrates the rate
sensors and the trackers' relative mounting in flight, and keeps the
calibration across restarts. The package also holds orientd-sim, a truth and
sensor simulator, and orientd-eval, which scores an output against it.")
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION misc)
set(CPACK_DEBIAN_PACKAGE_PRIORITY optional)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
# postinst falls back to adduser where systemd-sysusers is missing.
set(CPACK_DEBIAN_PACKAGE_DEPENDS "adduser")
# A cross build names its Debian architecture (cmake/toolchain-*.cmake); else dpkg's own.
if(ORIENTD_DEB_ARCH)
  set(CPACK_DEBIAN_PACKAGE_ARCHITECTURE "${ORIENTD_DEB_ARCH}")
endif()
# Stripped programs in the package, their debug symbols in orientd-dbgsym (.ddeb), found by
# build ID (scripts/build-deb builds with -g). CPack strips them itself once it has split the
# symbols off (CPACK_STRIP_FILES would strip them first and leave nothing to split), with the
# toolchain's objcopy and readelf: the build machine's know no other architecture.
set(CPACK_DEBIAN_DEBUGINFO_PACKAGE ON)
set(CPACK_OBJCOPY_EXECUTABLE "${CMAKE_OBJCOPY}")
set(CPACK_READELF_EXECUTABLE "${CMAKE_READELF}")
set(CPACK_DEBIAN_PACKAGE_CONTROL_EXTRA
    ${PROJECT_SOURCE_DIR}/systemd/deb/conffiles ${PROJECT_SOURCE_DIR}/systemd/deb/postinst
    ${PROJECT_SOURCE_DIR}/systemd/deb/prerm ${PROJECT_SOURCE_DIR}/systemd/deb/postrm)
set(CPACK_DEBIAN_PACKAGE_CONTROL_STRICT_PERMISSION ON)
include(CPack)
