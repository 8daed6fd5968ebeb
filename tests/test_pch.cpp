// The translation unit that compiles the tests' shared precompiled header (tests/CMakeLists.txt,
// ORIENTD_TEST_PCH); it has no code of its own.
