// The clock of a time-dependent problem: when the run ends, and when it writes monitor rows,
// fields, checkpoints and progress lines (Lethe's SimulationControl, ExaDG's TimeIntBase).
#ifndef valvefsi_core_time_control_h
#define valvefsi_core_time_control_h

#include <string>

namespace valvefsi
{
  class TimeControl
  {
  public:
    struct Settings
    {
      double       time_step            = 0; ///< (nominal) dt; sets the tolerance of time tests
      double       end_time             = 0;
      unsigned int max_steps            = 1000000000;
      unsigned int monitor_interval     = 1; ///< steps
      unsigned int output_interval      = 0; ///< steps, 0: off
      double       output_time_interval = 0; ///< simulated time, 0: off
      unsigned int checkpoint_interval  = 0; ///< steps, 0: off
      /// simulated time from the start time, 0: off (the shell dynamics' checkpoint interval)
      double checkpoint_time_interval = 0;
      /// progress lines every this many steps and after the last one (the shell dynamics'
      /// 'progress every'); 0: by wall time, see progress_due()
      unsigned int progress_interval = 0;
    };

    /// A clock that starts at @p start_time (a restart starts where the checkpoint was taken).
    explicit TimeControl(const Settings &settings, double start_time = 0);

    /// Whether another step is to be taken from time @p t after @p step steps.
    bool
    running(double t, unsigned int step) const;
    /// The step just taken is the last one (end time or step limit reached).
    bool
    is_last(double t, unsigned int step) const
    {
      return !running(t, step);
    }
    bool
    monitor_due(unsigned int step) const;
    /// Fields are due at every output_interval-th step and whenever @p t passed the next
    /// multiple of output_time_interval; a true answer moves that mark past @p t.
    bool
    output_due(double t, unsigned int step);
    bool
    checkpoint_due(unsigned int step) const;
    /// Checkpoints by step count or by simulated time (whenever @p t passed the next mark,
    /// start time + k checkpoint_time_interval; a true answer moves the mark past @p t), and
    /// with a time interval also after the last step.
    bool
    checkpoint_due(double t, unsigned int step);
    /// Progress lines: at most one per @p every seconds of wall time, and the final one.
    bool
    progress_due(double wall_seconds, bool final, double every = 2);
    /// Progress lines every progress_interval steps and the final one (by wall time, as
    /// above, if progress_interval is 0).
    bool
    progress_due(unsigned int step, double wall_seconds, bool final);
    /// The next time at which fields are due by output_time_interval. A restart that carries
    /// its own mark (the shell dynamics' checkpoint) sets it back with set_next_output_time().
    double
    next_output_time() const
    {
      return next_output;
    }
    void
    set_next_output_time(double t)
    {
      next_output = t;
    }
    /// Wall time left, from the rate since the start of this run.
    double
    eta(double wall_seconds, double t) const;
    const Settings &
    settings() const
    {
      return s;
    }
    /// Tolerance of time comparisons (1e-9 dt).
    double
    epsilon() const
    {
      return eps;
    }

  private:
    Settings s;
    double   start_time;
    double   eps;
    double   next_output;
    double   next_checkpoint;
    double   last_progress = 0;
  };
} // namespace valvefsi

#endif
