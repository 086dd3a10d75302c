// The translation unit that carries Catch2's precompiled header (tests/CMakeLists.txt, ffconform_catch_pch):
// every test program reuses it, so catch.hpp is parsed once per build instead of once per test file.
