#include <valvefsi/core/exceptions.h>

#include <deal.II/base/exceptions.h>

#include <sstream>

namespace valvefsi
{
  std::string
  exception_message(const std::exception &e)
  {
    std::string m = e.what();
    if (const auto *d = dynamic_cast<const dealii::ExceptionBase *>(&e))
      {
        std::ostringstream s;
        d->print_info(s);
        m = s.str();
      }
    while (!m.empty() && (m.back() == '\n' || m.back() == ' '))
      m.pop_back();
    const auto b = m.find_first_not_of(" \n");
    return b == std::string::npos ? m : m.substr(b);
  }
} // namespace valvefsi
