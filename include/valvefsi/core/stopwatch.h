// Adds the wall time of a scope to a running total (cost accounting of a module).
#ifndef valvefsi_core_stopwatch_h
#define valvefsi_core_stopwatch_h

#include <chrono>

namespace valvefsi
{
  class Stopwatch
  {
  public:
    explicit Stopwatch(double &total)
      : total(total)
      , start(std::chrono::steady_clock::now())
    {}
    ~Stopwatch()
    {
      total += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    }
    Stopwatch(const Stopwatch &) = delete;
    Stopwatch &
    operator=(const Stopwatch &) = delete;

  private:
    double                               &total;
    std::chrono::steady_clock::time_point start;
  };
} // namespace valvefsi

#endif
