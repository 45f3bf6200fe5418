#include <valvefsi/core/exceptions.h>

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
    std::vector<std::unique_ptr<Postprocessor<dim>>>
    PostprocessorRegistry<dim>::create(const std::vector<std::string> &list,
                                       const FluidParameters          &parameters) const
    {
      std::vector<std::string> chosen;
      if (list.size() == 1 && list[0] == "automatic")
        {
          std::vector<std::pair<unsigned int, std::string>> ordered;
          for (const auto &e : entries)
            if (e.second.implied(parameters))
              ordered.emplace_back(e.second.position, e.first);
          std::sort(ordered.begin(), ordered.end());
          for (const auto &o : ordered)
            chosen.push_back(o.second);
        }
      else
        for (const auto &name : list)
          {
            const auto it = entries.find(name);
            if (it == entries.end())
              {
                std::string known;
                for (const auto &e : entries)
                  known += (known.empty() ? "" : ", ") + e.first;
                throw InputError("parameter 'fluid/postprocessors/list': no postprocessor '" +
                                 name + "' (known: automatic, " + known + ")");
              }
            if (std::count(list.begin(), list.end(), name) > 1)
              throw InputError("parameter 'fluid/postprocessors/list': '" + name +
                               "' is listed twice");
            if (!it->second.implied(parameters))
              throw InputError("parameter 'fluid/postprocessors/list': postprocessor '" + name +
                               "' needs " + it->second.needs);
            chosen.push_back(name);
          }
      std::vector<std::unique_ptr<Postprocessor<dim>>> result;
      for (const auto &name : chosen)
        result.push_back(entries.at(name).create(parameters));
      return result;
    }

    template class PostprocessorRegistry<2>;
    template class PostprocessorRegistry<3>;
  } // namespace fluid
} // namespace valvefsi
