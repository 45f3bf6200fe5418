#include <valvefsi/core/time_control.h>

#include <algorithm>

namespace valvefsi
{
  TimeControl::TimeControl(const Settings &settings, const double start_time)
    : s(settings)
    , start_time(start_time)
    , eps(1e-9 * settings.time_step)
    , next_output(settings.output_time_interval)
    , next_checkpoint(start_time + settings.checkpoint_time_interval)
  {
    // a restart: the next field output is the first multiple of the interval after the start
    while (s.output_time_interval > 0 && next_output <= start_time + eps)
      next_output += s.output_time_interval;
  }

  bool
  TimeControl::running(const double t, const unsigned int step) const
  {
    return t < s.end_time - eps && step < s.max_steps;
  }

  bool
  TimeControl::monitor_due(const unsigned int step) const
  {
    return s.monitor_interval > 0 && step % s.monitor_interval == 0;
  }

  bool
  TimeControl::output_due(const double t, const unsigned int step)
  {
    const bool due = (s.output_interval > 0 && step % s.output_interval == 0) ||
                     (s.output_time_interval > 0 && t >= next_output - eps);
    if (due)
      while (next_output <= t + eps && s.output_time_interval > 0)
        next_output += s.output_time_interval;
    return due;
  }

  bool
  TimeControl::checkpoint_due(const unsigned int step) const
  {
    return s.checkpoint_interval > 0 && step % s.checkpoint_interval == 0;
  }

  bool
  TimeControl::checkpoint_due(const double t, const unsigned int step)
  {
    if (checkpoint_due(step))
      return true;
    if (!(s.checkpoint_time_interval > 0))
      return false;
    const bool due = t >= next_checkpoint - eps || is_last(t, step);
    if (due)
      while (next_checkpoint <= t + eps)
        next_checkpoint += s.checkpoint_time_interval;
    return due;
  }

  bool
  TimeControl::progress_due(const unsigned int step, const double wall_seconds, const bool final)
  {
    if (s.progress_interval == 0)
      return progress_due(wall_seconds, final);
    return final || step % s.progress_interval == 0;
  }

  bool
  TimeControl::progress_due(const double wall_seconds, const bool final, const double every)
  {
    if (!final && wall_seconds - last_progress <= every)
      return false;
    last_progress = wall_seconds;
    return true;
  }

  double
  TimeControl::eta(const double wall_seconds, const double t) const
  {
    return wall_seconds / std::max(t - start_time, 1e-300) * (s.end_time - t);
  }
} // namespace valvefsi
