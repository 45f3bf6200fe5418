#!/usr/bin/env python3
"""Write parameters/valve/transvalvular_pressure.csv: the closing pressure difference across an
aortic valve, p_aorta - p_ventricle in mmHg, over one cardiac cycle of 760 ms (79 beats/min).

Where the shape comes from. The thesis (3.3.5, Fig. 3.16) drives its valve with a physiological
transvalvular pressure difference for a human cycle of 760 ms, taken from its reference [7], but
gives no numbers. This curve is our own construction from the textbook phases of the left heart
(the Wiggers diagram, e.g. Guyton & Hall, Textbook of Medical Physiology, ch. 9; Klabunde,
Cardiovascular Physiology Concepts, ch. 4) for a normal adult at rest:

  phase                          time (ms)   p_aorta - p_ventricle (mmHg)
  ejection, forward gradient     0 - 290     0 -> -6 (peak at 60 ms) -> 0 at 240 ms -> +3 at 290
  (the ventricle is above the aorta; the valve is open)
  isovolumic relaxation          290 - 370   +3 -> +85 (ventricular pressure collapses from
                                             about 100 to 10 mmHg, aorta at 95-100 mmHg)
  diastole                       370 - 700   +85 -> +72 (aorta decays towards 80 mmHg, the
                                             ventricle fills at 5-10 mmHg)
  isovolumic contraction         700 - 760   +72 -> 0 (the ventricle rises to the aortic
                                             diastolic pressure, the valve opens)

Positive values push the leaflets from the aortic side (closing), negative values from the
ventricular side (opening). Between the listed values the curve is a smooth (cosine) blend, so
that the load has no kinks that would excite the undamped leaflet modes. Rerun this script to
change it; the scene reads the CSV with 'load curve file' and 'periodic load curve = true'.
"""
import math
import os

# (time in s, value in mmHg) knots; cosine blends in between
KNOTS = [
    (0.000, 0.0),
    (0.060, -6.0),
    (0.240, 0.0),
    (0.290, 3.0),
    (0.370, 85.0),
    (0.700, 72.0),
    (0.760, 0.0),
]


def value(t):
    for (t0, v0), (t1, v1) in zip(KNOTS, KNOTS[1:]):
        if t0 <= t <= t1:
            s = (t - t0) / (t1 - t0)
            return v0 + (v1 - v0) * 0.5 * (1.0 - math.cos(math.pi * s))
    raise ValueError(t)


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    with open(os.path.join(here, "transvalvular_pressure.csv"), "w") as f:
        f.write("# p_aorta - p_ventricle (mmHg) over one cycle of 760 ms; made by "
                "make_pressure_waveform.py (see its header for the source of the shape)\n")
        f.write("time,dp_mmHg\n")
        n = 760
        for k in range(n + 1):
            t = 0.760 * k / n
            f.write(f"{t:.4f},{value(t):.4f}\n")


if __name__ == "__main__":
    main()
