// Fluid postprocessors (ASPECT's "list of postprocessors"): each adds monitor columns, fields of
// the .pvtu output or files written with the fields, and is one class in one file under
// source/fluid/postprocessors/ with one registration line.
#ifndef valvefsi_fluid_postprocessor_h
#define valvefsi_fluid_postprocessor_h

#include <valvefsi/fluid/fluid_parameters.h>
#include <valvefsi/fluid/navier_stokes.h>

#include <deal.II/numerics/data_postprocessor.h>

#include <functional>
#include <iosfwd>
#include <map>
#include <memory>
#include <string>
#include <vector>

namespace valvefsi
{
  namespace fluid
  {
    /// A point of the parameters (a list of dim coordinates).
    template <int dim>
    dealii::Point<dim>
    to_point(const std::vector<double> &x)
    {
      dealii::Point<dim> p;
      for (unsigned int d = 0; d < dim; ++d)
        p[d] = x[d];
      return p;
    }

    /// Whether the cell's bounding box, widened by its diameter (a mapped cell may bulge
    /// beyond its vertices), meets one of @p regions: cells that do not are skipped.
    template <int dim, typename CellIterator>
    bool
    near_regions(const CellIterator &cell, const std::vector<Region> &regions)
    {
      const auto   box = cell->bounding_box();
      const double h   = cell->diameter();
      for (const auto &r : regions)
        {
          bool overlap = true;
          for (unsigned int d = 0; d < dim; ++d)
            overlap = overlap && box.lower_bound(d) - h <= r.upper[d] &&
                      box.upper_bound(d) + h >= r.lower[d];
          if (overlap)
            return true;
        }
      return false;
    }

    /**
     * Calls @p f(x, JxW, u, grad u, k) at every velocity quadrature point x (Gauss rule of
     * the velocity degree + 1) of the locally owned cells that lies in region k of @p regions,
     * once per region holding it, cells in mesh order. JxW is that of the mesh (without the
     * 2 pi r of the axisymmetric geometry). Cells that miss every region are skipped.
     */
    template <int dim>
    void
    for_each_point_in_regions(const NavierStokes<dim>                &solver,
                              const std::vector<Region>              &regions,
                              const std::function<void(const dealii::Point<dim> &,
                                                       double,
                                                       const dealii::Tensor<1, dim> &,
                                                       const dealii::Tensor<2, dim> &,
                                                       std::size_t)> &f);

    template <int dim>
    class Postprocessor
    {
    public:
      virtual ~Postprocessor() = default;

      /// Called once the coarse mesh exists, before anything is written (no DoFs, no mapping
      /// yet): checks of the inputs against the mesh, throwing InputError.
      virtual void
      check_mesh(const dealii::Triangulation<dim> &)
      {}
      /// Called once the solver has its mesh (before the first row): load tables, check points.
      virtual void
      initialize(const NavierStokes<dim> &)
      {}
      /// Names of the monitor columns this postprocessor adds (in monitor.csv, for checks).
      virtual std::vector<std::string>
      columns() const
      {
        return {};
      }
      /// Whether execute() reads the integral quantities (one shared cell loop per row).
      virtual bool
      needs_flow_quantities() const
      {
        return false;
      }
      /// Appends the values of columns() for the current state to @p row. Collective.
      virtual void
      execute(const NavierStokes<dim> &, const FlowQuantities<dim> &, std::vector<double> &row)
      {
        (void)row;
      }
      /// A field computed from the velocity for the .pvtu output (nullptr: none).
      virtual const dealii::DataPostprocessor<dim> *
      velocity_field() const
      {
        return nullptr;
      }
      /// Fields with DoF handlers of their own on the fluid's mesh, for the .pvtu output.
      virtual std::vector<DofField<dim>>
      dof_fields() const
      {
        return {};
      }
      /// Called after every accepted time step (collective): postprocessors with a state that
      /// evolves with the flow (transported scalars) advance it here.
      virtual void
      after_step(const NavierStokes<dim> &)
      {}
      /// A line for the end-of-run report (e.g. the cost of a transported field); "" for none.
      virtual std::string
      summary(const NavierStokes<dim> &) const
      {
        return "";
      }
      /// Files written whenever fields are written (rank 0 writes, all ranks take part).
      virtual void
      write_files(const NavierStokes<dim> &, const std::string &directory, bool is_root) const
      {
        (void)directory;
        (void)is_root;
      }
      /// State carried over a restart (e.g. running averages); nothing by default.
      virtual void
      save(std::ostream &) const
      {}
      virtual void
      load(std::istream &)
      {}
    };

    /// A postprocessor whose columns are integrals of the shared cell loop (FlowQuantities).
    template <int dim>
    class FlowQuantitiesPostprocessor : public Postprocessor<dim>
    {
    public:
      bool
      needs_flow_quantities() const override
      {
        return true;
      }
      void
      execute(const NavierStokes<dim> &,
              const FlowQuantities<dim> &q,
              std::vector<double>       &row) override
      {
        add_values(q, row);
      }
      /// Appends the values of columns() computed from @p q.
      virtual void
      add_values(const FlowQuantities<dim> &q, std::vector<double> &row) const = 0;
    };

    /**
     * The registered fluid postprocessors. Each entry says when it is 'implied' by the scene
     * (its monitor settings are given) and where it stands in the automatic list, so that
     * 'set list = automatic' builds today's monitors in today's column order.
     */
    template <int dim>
    class PostprocessorRegistry
    {
    public:
      struct Entry
      {
        std::string                                                                 description;
        unsigned int                                                                position = 0;
        std::string                                                                 needs;
        std::function<bool(const FluidParameters &)>                                implied;
        std::function<std::unique_ptr<Postprocessor<dim>>(const FluidParameters &)> create;
      };

      static PostprocessorRegistry &
      instance();

      bool
      add(const std::string &name, Entry entry);

      /// The postprocessors of @p list ('automatic' or names separated by commas), in list
      /// order (automatic: by position, those implied). Throws InputError for an unknown name
      /// or a listed postprocessor whose settings are missing.
      std::vector<std::unique_ptr<Postprocessor<dim>>>
      create(const std::vector<std::string> &list, const FluidParameters &parameters) const;

      /// Names and descriptions, for the parameter documentation.
      std::string
      documentation() const;
      /// Throws InputError (naming @p key) unless @p list is 'automatic' alone or known names,
      /// each once (at parse time; create() checks the settings they need).
      void
      check_names(const std::vector<std::string> &list, const std::string &key) const;
      std::vector<std::string>
      names() const;

    private:
      std::map<std::string, Entry> entries;
    };
  } // namespace fluid
} // namespace valvefsi

/**
 * Registers @p classname (a template on dim with a constructor from const FluidParameters &
 * and a static implied(const FluidParameters &)) for dim = 2 and 3.
 */
#define VALVEFSI_REGISTER_FLUID_POSTPROCESSOR(classname, name, position, needs, description)     \
  namespace                                                                                      \
  {                                                                                              \
    template <int dim>                                                                           \
    bool register_##classname()                                                                  \
    {                                                                                            \
      return ::valvefsi::fluid::PostprocessorRegistry<dim>::instance().add(                      \
        name,                                                                                    \
        {description,                                                                            \
         position,                                                                               \
         needs,                                                                                  \
         [](const ::valvefsi::fluid::FluidParameters &p) { return classname<dim>::implied(p); }, \
         [](const ::valvefsi::fluid::FluidParameters &p)                                         \
           -> std::unique_ptr<::valvefsi::fluid::Postprocessor<dim>> {                           \
           return std::make_unique<classname<dim>>(p);                                           \
         }});                                                                                    \
    }                                                                                            \
    const bool registered_2d_##classname = register_##classname<2>();                            \
    const bool registered_3d_##classname = register_##classname<3>();                            \
  }

#endif
