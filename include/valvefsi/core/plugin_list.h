// Choosing plugins from a list parameter ('automatic' or names separated by commas), shared by
// the postprocessor registries of the fluid and the shells.
#ifndef valvefsi_core_plugin_list_h
#define valvefsi_core_plugin_list_h

#include <valvefsi/core/exceptions.h>

#include <algorithm>
#include <string>
#include <utility>
#include <vector>

namespace valvefsi
{
  /// Throws InputError (naming @p key) unless @p list is 'automatic' alone or names of
  /// @p entries (a map from name to an entry), each once.
  template <typename Entries>
  void
  check_plugin_names(const std::vector<std::string> &list,
                     const Entries                  &entries,
                     const std::string              &key)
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

  /// The names chosen by @p list: for 'automatic' every entry whose implied(setup) holds, by
  /// its position; otherwise the listed names in list order, each of which must be implied
  /// (else InputError saying what it needs). Entries have position, needs and implied.
  template <typename Entries, typename Setup>
  std::vector<std::string>
  choose_plugins(const std::vector<std::string> &list,
                 const Entries                  &entries,
                 const Setup                    &setup,
                 const std::string              &key)
  {
    check_plugin_names(list, entries, key);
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
        return chosen;
      }
    for (const auto &name : list)
      {
        const auto &e = entries.at(name);
        if (!e.implied(setup))
          throw InputError("parameter '" + key + "': postprocessor '" + name + "' needs " +
                           e.needs);
        chosen.push_back(name);
      }
    return chosen;
  }
} // namespace valvefsi

#endif
