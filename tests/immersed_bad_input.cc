// Bad input of the immersed layer: every broken surface or scheme setting is rejected before
// anything is written, with exit status 2 and a message naming the surface or the parameter.
#include <filesystem>
#include <fstream>

#include "scene_tools.h"
#include "tests.h"

namespace
{
  using namespace valvefsi_tests;

  const std::string scene_2d = R"(set dimension = 2
set problem = fluid
set output directory = bad_output
subsection fluid
  set kinematic viscosity = 0.01
  subsection mesh
    set type = hyper rectangle
    set lower corner = 0, 0
    set upper corner = 1, 1
    set initial refinement = 3
  end
  subsection time stepping
    set time step = 0.01
    set end time = 0.02
  end
  subsection boundary conditions
    set no slip = 0, 1, 2, 3
  end
end
subsection immersed
  subsection surface 1
    set type = circle
    set centre = 0.5, 0.5
    set radius = 0.2
  end
end
)";

  const std::string scene_3d = R"(set dimension = 3
set problem = fluid
set output directory = bad_output
subsection fluid
  set kinematic viscosity = 0.01
  subsection mesh
    set type = hyper rectangle
    set lower corner = 0, 0, 0
    set upper corner = 1, 1, 1
    set initial refinement = 1
  end
  subsection time stepping
    set time step = 0.01
    set end time = 0.02
  end
  subsection boundary conditions
    set no slip = 0, 1, 2, 3, 4, 5
  end
end
subsection immersed
  subsection surface 1
    set type = file
    set file = surface.obj
  end
end
)";

  /// Runs @p text, prints the exit status and the error line, checks that nothing was written.
  void
  expect_error(const std::string &what, const std::string &text)
  {
    expect_bad_input(what, text, "bad_immersed");
  }
} // namespace

int
main()
{
  initlog();
  std::string s = scene_2d;
  replace(s, "set centre = 0.5, 0.5", "set centre = 1.5, 0.5");
  expect_error("surface outside the domain", s);

  s = scene_2d;
  replace(s,
          "    set type = circle\n    set centre = 0.5, 0.5\n    set radius = 0.2\n",
          "    set type = polyline\n    set closed = true\n"
          "    set points = 0.2, 0.2 ; 0.8, 0.8 ; 0.8, 0.2 ; 0.2, 0.8\n");
  expect_error("self-intersecting polyline", s);

  s = scene_2d;
  replace(s, "subsection immersed\n", "subsection immersed\n  set scheme = sharp\n");
  expect_error("unknown scheme", s);

  s = scene_2d;
  replace(s,
          "subsection immersed\n",
          "subsection immersed\n  subsection augmented lagrangian\n    set penalty = 0\n  end\n");
  expect_error("zero penalty", s);

  s = scene_2d;
  replace(s, "set type = circle", "set type = sphere");
  expect_error("3D surface in a 2D scene", s);

  // a mechanical leaflet whose hinge lies outside its disk, and one whose outer arm points
  // towards the axis (angle of the sign opposite to the hinge offset's)
  const std::string leaflet = "    set type = leaflet\n    set centre = 0.5, 0.5, 0.5\n"
                              "    set axis = 1, 0, 0\n    set radius = 0.3\n"
                              "    set hinge offset = 0.2\n    set leaflet angle = 59\n";
  s                         = scene_3d;
  replace(s, "    set type = file\n    set file = surface.obj\n", leaflet);
  replace(s, "set hinge offset = 0.2", "set hinge offset = 0.35");
  expect_error("leaflet hinge outside the disk", s);

  s = scene_3d;
  replace(s, "    set type = file\n    set file = surface.obj\n", leaflet);
  replace(s, "set leaflet angle = 59", "set leaflet angle = -59");
  expect_error("leaflet outer arm towards the axis", s);

  // a sinus that reaches beyond the end of the pipe
  s = scene_3d;
  replace(s, "    set type = file\n    set file = surface.obj\n", leaflet);
  replace(s,
          "    set type = hyper rectangle\n    set lower corner = 0, 0, 0\n"
          "    set upper corner = 1, 1, 1\n",
          "    set type = pipe\n    set radius = 0.5\n    set length = 1\n"
          "    set sinus start = 0.8\n    set sinus length = 0.4\n");
  expect_error("sinus beyond the pipe's end", s);

  // three triangles on one edge: not a manifold
  std::ofstream("surface.obj") << "v 0.2 0.5 0.5\nv 0.8 0.5 0.5\nv 0.5 0.8 0.5\nv 0.5 0.2 0.5\n"
                                  "v 0.5 0.5 0.8\nf 1 2 3\nf 1 2 4\nf 1 2 5\n";
  expect_error("non-manifold surface file", scene_3d);

  // two triangles crossing each other
  std::ofstream("surface.obj") << "v 0.2 0.2 0.5\nv 0.8 0.2 0.5\nv 0.5 0.8 0.5\n"
                                  "v 0.5 0.4 0.2\nv 0.5 0.4 0.8\nv 0.5 0.9 0.5\n"
                                  "f 1 2 3\nf 4 5 6\n";
  expect_error("self-intersecting surface file", scene_3d);
  return 0;
}
