// The start-up check's other answer, for real: advroad's interposition loaded where it
// cannot take (a module dlopen'ed with RTLD_LOCAL, see ipopt_unbound_module.cpp), so
// that Ipopt's `linear_solver pardiso` runs libipopt's own Pardiso loader. The check
// must say "not in effect", and mpc.linear_solver ldlt must fall back to MUMPS with one
// warning. (This executable does not link advroad_mpc: nothing here defines pardiso_.)
#include <gtest/gtest.h>

#include <coin/IpIpoptApplication.hpp>
#include <dlfcn.h>

#include <string>

namespace {

class UnboundInterposition : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    // libipopt in the global scope first, as in an executable that loads a plugin.
    Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
    module_ = dlopen(ADVROAD_UNBOUND_MODULE, RTLD_NOW | RTLD_LOCAL);
  }
  template <typename F>
  static F entry(const char* name) {
    return reinterpret_cast<F>(dlsym(module_, name));
  }
  static void* module_;
};
void* UnboundInterposition::module_ = nullptr;

TEST_F(UnboundInterposition, LibipoptKeepsItsOwnPardisoEntryPoints) {
  ASSERT_NE(module_, nullptr) << dlerror();
  void* libipopt = dlopen("libipopt.so.1", RTLD_LAZY | RTLD_NOLOAD);
  ASSERT_NE(libipopt, nullptr);
  void* own = dlsym(libipopt, "pardiso_");
  dlclose(libipopt);
  EXPECT_EQ(dlsym(RTLD_DEFAULT, "pardiso_"), own);
  EXPECT_NE(dlsym(module_, "pardiso_"), own);  // the module has its own, unseen by libipopt
}

TEST_F(UnboundInterposition, TheCheckSaysNotInEffect) {
  ASSERT_NE(module_, nullptr) << dlerror();
  // Ipopt's own Pardiso path finds no Pardiso library: the probe fails, nothing counted.
  EXPECT_EQ(entry<long (*)(const char*)>("advroad_test_probe")("pardiso"), -1);
  EXPECT_EQ(entry<long (*)(const char*)>("advroad_test_probe")("mumps"), 0);
  EXPECT_EQ(entry<int (*)()>("advroad_test_binding_in_effect")(), 0);
}

TEST_F(UnboundInterposition, LdltFallsBackToMumpsWithOneWarning) {
  ASSERT_NE(module_, nullptr) << dlerror();
  const auto apply = entry<int (*)()>("advroad_test_apply_ldlt_gives_mumps");
  ::testing::internal::CaptureStderr();
  const int first = apply(), second = apply();
  const std::string warnings = ::testing::internal::GetCapturedStderr();
  EXPECT_EQ(first, 1);
  EXPECT_EQ(second, 1);
  const std::string warning = "mpc.linear_solver ldlt is not in effect";
  const auto at = warnings.find(warning);
  ASSERT_NE(at, std::string::npos) << warnings;
  EXPECT_EQ(warnings.find(warning, at + 1), std::string::npos) << "warned twice: " << warnings;
}

}  // namespace
