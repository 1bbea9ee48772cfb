// The host of the test executables' precompiled header (tests/CMakeLists.txt, DKF_PCH): an
// executable with the compile flags of the tests that reuse it. It is built, never run.
int main() {
  return 0;
}
