// The valvefsi executable: read a scene, check it, build the modules it uses, run it.
#include <valvefsi/core/exceptions.h>
#include <valvefsi/core/output.h>
#include <valvefsi/core/problem.h>
#include <valvefsi/core/version.h>

#include <valvefsi/fluid/fluid_parameters.h>
#include <valvefsi/fluid/ring_tracker.h>

#include <deal.II/base/exceptions.h>
#include <deal.II/base/mpi.h>
#include <deal.II/base/parameter_handler.h>

#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

namespace
{
  using namespace valvefsi;

  void
  print_help()
  {
    std::cout
      << "valvefsi " << version_string
      << " -- fluid-structure interaction of heart valves on deal.II\n\n"
         "Usage:\n"
         "  valvefsi scene.prm                 run the scene\n"
         "  mpirun -np N valvefsi scene.prm    run in parallel\n"
         "  valvefsi --validate scene.prm      check the scene file and its inputs, run nothing\n"
         "  valvefsi --retrack scene.prm [run directory]\n"
         "                                     run the vortex-ring tracker again, with the\n"
         "                                     scene's 'fluid/vortex rings' settings, on the planes\n"
         "                                     a run recorded (vortex_planes.bin of the run\n"
         "                                     directory, default the scene's output directory);\n"
         "                                     writes vortex_ring_*.csv into that directory\n"
         "  valvefsi --print-parameters        every parameter with its documentation (.prm)\n"
         "  valvefsi --help | --version\n\n"
         "Exit status: 0 success, 1 usage error, 2 bad input, 3 solver failure,\n"
         "4 an accuracy check of the scene ('checks') failed.\n"
         "Outputs go to 'output directory' (default output/<scene name>): ParaView .pvd/.vtu,\n"
         "CSV monitors, the parameters as used, and summary.txt.\n";
  }

  void
  declare_everything(dealii::ParameterHandler &prm)
  {
    declare_global_parameters(prm);
    ModuleParameters::declare_all(prm);
  }

  /// Checks that @p file can be read, then reads its dimension (it decides which
  /// instantiation is built, so it comes before everything else) and the whole scene into
  /// @p prm. Returns the dimension.
  unsigned int
  read_scene(const std::string &file, dealii::ParameterHandler &prm)
  {
    if (!std::filesystem::exists(file))
      throw InputError(file + ": no such parameter file");
    {
      std::ifstream probe(file);
      if (!probe)
        throw InputError(file + ": cannot be read");
    }
    unsigned int dimension = 3;
    {
      dealii::ParameterHandler pre;
      pre.declare_entry("dimension", "3", dealii::Patterns::Integer(2, 3), "");
      pre.parse_input(file, "", true);
      dimension = pre.get_integer("dimension");
    }
    declare_everything(prm);
    prm.parse_input(file);
    return dimension;
  }

  int
  retrack(const std::string &file, std::string directory, const bool is_root)
  {
    dealii::ParameterHandler prm;
    const unsigned int       dimension = read_scene(file, prm);
    if (directory.empty())
      directory = prm.get("output directory");
    if (directory.empty())
      directory = "output/" + std::filesystem::path(file).stem().string();
    set_scene_directory(std::filesystem::path(file).parent_path().string());
    const auto fluid = fluid::parse_fluid_parameters(prm, dimension);
    if (!fluid.vortex_rings.enabled)
      throw InputError(file + ": 'fluid/vortex rings/track' is false: nothing to retrack");
    if (is_root)
      {
        const unsigned int n =
          fluid::retrack_recorded_planes(fluid.vortex_rings, directory, directory);
        std::cout << "valvefsi: tracked " << n << " recorded planes of " << directory
                  << "; ring files written there" << std::endl;
      }
    return 0;
  }

  int
  run(const std::string &file,
      const bool         validate_only,
      const bool         is_root,
      const unsigned int n_ranks)
  {
    dealii::ParameterHandler prm;
    const unsigned int       dimension = read_scene(file, prm);

    RunContext context;
    context.parameter_file   = file;
    context.scene_name       = std::filesystem::path(file).stem().string();
    context.dimension        = dimension;
    context.test_mode        = prm.get_bool("test mode");
    context.timer_output     = prm.get_bool("timer output") && !context.test_mode;
    context.is_root          = is_root;
    context.n_ranks          = n_ranks;
    context.output_directory = prm.get("output directory");
    if (context.output_directory.empty())
      context.output_directory = "output/" + context.scene_name;
    std::ostringstream null_stream;
    context.screen = is_root ? &std::cout : &null_stream;

    set_scene_directory(std::filesystem::path(file).parent_path().string());
    // building the problem checks every input (meshes, functions, tables) and writes nothing
    auto problem = ProblemRegistry::instance().create(prm, "problem", false);
    if (validate_only)
      {
        if (is_root)
          std::cout << file << ": valid (" << prm.get("problem") << ", dimension " << dimension
                    << ")" << std::endl;
        return 0;
      }
    if (is_root)
      {
        create_directories(context.output_directory);
        std::ofstream used(context.output_directory + "/parameters.prm");
        prm.print_parameters(used, dealii::ParameterHandler::ShortPRM);
      }
    problem->run(context);
    return 0;
  }
} // namespace

int
main(int argc, char **argv)
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  const bool         is_root = dealii::Utilities::MPI::this_mpi_process(MPI_COMM_WORLD) == 0;
  const unsigned int n_ranks = dealii::Utilities::MPI::n_mpi_processes(MPI_COMM_WORLD);
  dealii::deal_II_exceptions::disable_abort_on_exception();

  std::vector<std::string> args(argv + 1, argv + argc);
  bool                     validate = false, retrack_mode = false;
  std::string              file, directory;
  for (const auto &a : args)
    {
      if (a == "--help" || a == "-h")
        {
          if (is_root)
            print_help();
          return 0;
        }
      if (a == "--version")
        {
          if (is_root)
            std::cout << "valvefsi " << valvefsi::version_string << std::endl;
          return 0;
        }
      if (a == "--print-parameters")
        {
          dealii::ParameterHandler prm;
          declare_everything(prm);
          if (is_root)
            prm.print_parameters(std::cout, dealii::ParameterHandler::PRM);
          return 0;
        }
      if (a == "--validate")
        validate = true;
      else if (a == "--retrack")
        retrack_mode = true;
      else if (!a.empty() && a[0] == '-')
        {
          if (is_root)
            std::cerr << "valvefsi: unknown option '" << a << "' (see --help)" << std::endl;
          return 1;
        }
      else if (file.empty())
        file = a;
      else if (retrack_mode && directory.empty())
        directory = a;
      else
        {
          if (is_root)
            std::cerr << "valvefsi: more than one parameter file given (see --help)" << std::endl;
          return 1;
        }
    }
  if (file.empty())
    {
      if (is_root)
        std::cerr << "valvefsi: no parameter file given (see --help)" << std::endl;
      return 1;
    }

  try
    {
      return retrack_mode ? retrack(file, directory, is_root)
                          : run(file, validate, is_root, n_ranks);
    }
  catch (const valvefsi::InputError &e)
    {
      if (is_root)
        std::cerr << "valvefsi: error in the input: " << e.what() << std::endl;
      return 2;
    }
  catch (const valvefsi::CheckError &e)
    {
      if (is_root)
        std::cerr << "valvefsi: an accuracy check failed: " << e.what() << std::endl;
      return 4;
    }
  catch (const valvefsi::SolverError &e)
    {
      if (is_root)
        std::cerr << "valvefsi: the computation failed: " << e.what() << std::endl;
      return 3;
    }
  catch (const std::exception &e)
    {
      // deal.II's ParameterHandler reports bad lines, keys and values with file and line
      if (is_root)
        std::cerr << "valvefsi: error in the input: " << exception_message(e) << std::endl;
      return 2;
    }
}
