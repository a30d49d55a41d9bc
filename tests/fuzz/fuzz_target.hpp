#pragma once
// What every fuzz target shares: a parser may refuse its input only with its
// own error type, the one the tools turn into a message naming the field;
// anything else escaping (another exception, a crash, a sanitizer report) is
// a finding.
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <typeinfo>

namespace mcq::fuzz {

[[noreturn]] inline void finding(const std::exception& e) {
  std::fprintf(stderr, "finding: %s escaped: %s\n", typeid(e).name(), e.what());
  std::abort();
}

// Runs f; Allowed (the parser's error) is the expected refusal.
template <class Allowed, class F>
void expectOnly(F&& f) {
  try {
    f();
  } catch (const Allowed&) {
  } catch (const std::exception& e) {
    finding(e);
  }
}

}  // namespace mcq::fuzz
