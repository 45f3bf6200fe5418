// Name-based registry of pluggable models (ASPECT-style plugins).
#ifndef valvefsi_core_registry_h
#define valvefsi_core_registry_h

#include <deal.II/base/parameter_handler.h>

#include <functional>
#include <map>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>

namespace valvefsi
{
  /**
   * A registry of implementations of @p Interface, each with a name, a description that becomes
   * the parameter documentation, a function that declares its parameters in a subsection of its
   * own name, and a factory that builds it from parsed parameters. Adding a model means one new
   * file with one VALVEFSI_REGISTER(...) line; nothing central is edited.
   */
  template <typename Interface>
  class Registry
  {
  public:
    struct Entry
    {
      std::string                                                           description;
      std::function<void(dealii::ParameterHandler &)>                       declare;
      std::function<std::unique_ptr<Interface>(dealii::ParameterHandler &)> create;
    };

    static Registry &
    instance()
    {
      static Registry registry;
      return registry;
    }

    bool
    add(const std::string &name, Entry entry)
    {
      if (!entries.emplace(name, std::move(entry)).second)
        throw std::logic_error("two models registered under the name '" + name + "'");
      return true;
    }

    /// "name1|name2|..." for Patterns::Selection.
    std::string
    names() const
    {
      std::string s;
      for (const auto &e : entries)
        s += (s.empty() ? "" : "|") + e.first;
      return s;
    }

    /// Text listing every model with its description, for the documentation of the selector.
    std::string
    documentation(const std::string &what) const
    {
      std::ostringstream s;
      s << "Select the " << what << ". Available:";
      for (const auto &e : entries)
        s << " `" << e.first << "': " << e.second.description;
      return s.str();
    }

    /// Declare the selector entry @p key and every model's subsection.
    void
    declare(dealii::ParameterHandler &prm,
            const std::string        &key,
            const std::string        &default_name,
            const std::string        &what) const
    {
      prm.declare_entry(key,
                        default_name,
                        dealii::Patterns::Selection(names()),
                        documentation(what));
      for (const auto &e : entries)
        {
          prm.enter_subsection(e.first);
          e.second.declare(prm);
          prm.leave_subsection();
        }
    }

    /// Build the model selected by @p key; parameters are read in its subsection unless
    /// @p own_subsection is false (problems read the whole file).
    std::unique_ptr<Interface>
    create(dealii::ParameterHandler &prm,
           const std::string        &key,
           const bool                own_subsection = true) const
    {
      const std::string name = prm.get(key);
      const auto        it   = entries.find(name);
      if (it == entries.end())
        throw std::logic_error("no model named '" + name + "'");
      if (!own_subsection)
        return it->second.create(prm);
      prm.enter_subsection(name);
      auto model = it->second.create(prm);
      prm.leave_subsection();
      return model;
    }

    bool
    has(const std::string &name) const
    {
      return entries.count(name) > 0;
    }

  private:
    std::map<std::string, Entry> entries;
  };
} // namespace valvefsi

/**
 * Register class @p classname (with static declare_parameters(ParameterHandler&) and a
 * constructor from ParameterHandler&) under @p name in the registry of @p interface.
 */
#define VALVEFSI_REGISTER(interface, classname, name, description)                       \
  namespace                                                                              \
  {                                                                                      \
    const bool registered_##classname = ::valvefsi::Registry<interface>::instance().add( \
      name,                                                                              \
      {description,                                                                      \
       [](dealii::ParameterHandler &prm) { classname::declare_parameters(prm); },        \
       [](dealii::ParameterHandler &prm) -> std::unique_ptr<interface> {                 \
         return std::make_unique<classname>(prm);                                        \
       }});                                                                              \
  }

#endif
