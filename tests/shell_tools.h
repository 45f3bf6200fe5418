// Helpers shared by the shell unit tests.
#ifndef valvefsi_tests_shell_tools_h
#define valvefsi_tests_shell_tools_h

#include <valvefsi/shell/material.h>

#include <deal.II/base/parameter_handler.h>

#include <memory>
#include <string>
#include <utility>
#include <vector>

/// A registered shell material built from (key, value) settings of its subsection.
inline std::shared_ptr<const valvefsi::shell::Material>
make_material(const std::string                                      &name,
              const std::vector<std::pair<std::string, std::string>> &values)
{
  using valvefsi::shell::MaterialRegistry;
  dealii::ParameterHandler prm;
  MaterialRegistry::instance().declare(prm, "model", name, "material");
  prm.set("model", name);
  prm.enter_subsection(name);
  for (const auto &[k, v] : values)
    prm.set(k, v);
  prm.leave_subsection();
  return MaterialRegistry::instance().create(prm, "model");
}

#endif
