// Errors that reach the user: bad input files, unphysical values, diverged solves.
#ifndef valvefsi_core_exceptions_h
#define valvefsi_core_exceptions_h

#include <exception>
#include <stdexcept>
#include <string>

namespace valvefsi
{
  /**
   * An error in what the user gave us (parameter file, mesh, CSV table, values out of range).
   * The message names the file, line, key or entity and says what to fix. main() prints it and
   * exits with status 2 before any output is written.
   */
  class InputError : public std::runtime_error
  {
  public:
    explicit InputError(const std::string &message)
      : std::runtime_error(message)
    {}
  };

  /**
   * A computation that failed (Newton divergence, NaN, singular matrix). main() prints it and
   * exits with status 3; results written up to the last good step stay valid.
   */
  class SolverError : public std::runtime_error
  {
  public:
    explicit SolverError(const std::string &message)
      : std::runtime_error(message)
    {}
  };

  /**
   * The text a user needs from an exception: for deal.II exceptions their "additional
   * information" without the banner (file, line, condition), trimmed; what() otherwise.
   */
  std::string
  exception_message(const std::exception &e);

  /// A scene's accuracy check (a result outside its stated tolerance of a reference); exit 4.
  class CheckError : public std::runtime_error
  {
  public:
    explicit CheckError(const std::string &message)
      : std::runtime_error(message)
    {}
  };
} // namespace valvefsi

#endif
