#include <valvefsi/core/exceptions.h>
#include <valvefsi/core/plugin_list.h>

#include <valvefsi/fluid/postprocessor.h>

#include <algorithm>
#include <sstream>
#include <stdexcept>

namespace valvefsi
{
  namespace fluid
  {
    template <int dim>
    PostprocessorRegistry<dim> &
    PostprocessorRegistry<dim>::instance()
    {
      static PostprocessorRegistry<dim> registry;
      return registry;
    }

    template <int dim>
    bool
    PostprocessorRegistry<dim>::add(const std::string &name, Entry entry)
    {
      if (!entries.emplace(name, std::move(entry)).second)
        throw std::logic_error("two fluid postprocessors registered under the name '" + name + "'");
      return true;
    }

    template <int dim>
    std::vector<std::string>
    PostprocessorRegistry<dim>::names() const
    {
      std::vector<std::string> n;
      for (const auto &e : entries)
        n.push_back(e.first);
      return n;
    }

    template <int dim>
    std::string
    PostprocessorRegistry<dim>::documentation() const
    {
      std::ostringstream s;
      for (const auto &e : entries)
        s << " `" << e.first << "': " << e.second.description;
      return s.str();
    }

    template <int dim>
    void
    PostprocessorRegistry<dim>::check_names(const std::vector<std::string> &list,
                                            const std::string              &key) const
    {
      check_plugin_names(list, entries, key);
    }

    template <int dim>
    std::vector<std::unique_ptr<Postprocessor<dim>>>
    PostprocessorRegistry<dim>::create(const std::vector<std::string> &list,
                                       const FluidParameters          &parameters) const
    {
      const auto chosen = choose_plugins(list, entries, parameters, "fluid/postprocessors/list");
      std::vector<std::unique_ptr<Postprocessor<dim>>> result;
      for (const auto &name : chosen)
        result.push_back(entries.at(name).create(parameters));
      return result;
    }

    template class PostprocessorRegistry<2>;
    template class PostprocessorRegistry<3>;
  } // namespace fluid
} // namespace valvefsi
