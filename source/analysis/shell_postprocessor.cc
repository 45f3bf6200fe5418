#include <valvefsi/core/exceptions.h>

#include <valvefsi/analysis/shell_postprocessor.h>

#include <algorithm>
#include <sstream>
#include <stdexcept>

namespace valvefsi
{
  namespace analysis
  {
    ShellPostprocessorRegistry &
    ShellPostprocessorRegistry::instance()
    {
      static ShellPostprocessorRegistry registry;
      return registry;
    }

    bool
    ShellPostprocessorRegistry::add(const std::string &name, Entry entry)
    {
      if (!entries.emplace(name, std::move(entry)).second)
        throw std::logic_error("two shell postprocessors registered under the name '" + name + "'");
      return true;
    }

    std::string
    ShellPostprocessorRegistry::documentation() const
    {
      std::ostringstream s;
      for (const auto &e : entries)
        s << " `" << e.first << "': " << e.second.description;
      return s.str();
    }

    void
    ShellPostprocessorRegistry::check_names(const std::vector<std::string> &list,
                                            const std::string              &key) const
    {
      if (list.empty())
        throw InputError("parameter '" + key + "': give 'automatic' or names");
      if (list.size() == 1 && list[0] == "automatic")
        return;
      for (const auto &name : list)
        {
          if (name == "automatic")
            throw InputError("parameter '" + key + "': 'automatic' stands alone");
          if (entries.find(name) == entries.end())
            {
              std::string known;
              for (const auto &e : entries)
                known += (known.empty() ? "" : ", ") + e.first;
              throw InputError("parameter '" + key + "': no postprocessor '" + name +
                               "' (known: automatic, " + known + ")");
            }
          if (std::count(list.begin(), list.end(), name) > 1)
            throw InputError("parameter '" + key + "': '" + name + "' is listed twice");
        }
    }

    std::vector<std::pair<std::string, std::unique_ptr<ShellPostprocessor>>>
    ShellPostprocessorRegistry::create(const std::vector<std::string> &list,
                                       const ShellPostprocessorSetup  &setup,
                                       const std::string              &key) const
    {
      check_names(list, key);
      std::vector<std::string> chosen;
      if (list.size() == 1 && list[0] == "automatic")
        {
          std::vector<std::pair<unsigned int, std::string>> ordered;
          for (const auto &e : entries)
            if (e.second.implied(setup))
              ordered.emplace_back(e.second.position, e.first);
          std::sort(ordered.begin(), ordered.end());
          for (const auto &o : ordered)
            chosen.push_back(o.second);
        }
      else
        for (const auto &name : list)
          {
            const Entry &e = entries.at(name);
            if (!e.implied(setup))
              throw InputError("parameter '" + key + "': postprocessor '" + name + "' needs " +
                               e.needs);
            chosen.push_back(name);
          }
      std::vector<std::pair<std::string, std::unique_ptr<ShellPostprocessor>>> result;
      for (const auto &name : chosen)
        {
          result.emplace_back(name, entries.at(name).create());
          result.back().second->initialize(setup);
        }
      return result;
    }
  } // namespace analysis
} // namespace valvefsi
