// The plate of problem.json (Sullivan & Zhang 1997, first example) built with Gmsh's OpenCASCADE
// kernel and exported by it (STEP), then written as IGES by OpenCASCADE's IGESControl_Writer:
//   data/plate/make_plate_igs   (gmsh plate.geo -0 -o plate.step; step_to_iges plate.step plate.igs)
SetFactory("OpenCASCADE");
Disk(1) = {0, 0, 0, 50};
Disk(2) = {-25, 15, 0, 8};
Disk(3) = {20, 25, 0, 6};
// crescent: between two three-point arcs through (-12,-20), (0,-34)/(0,-27), (12,-20); Gmsh's
// Circle is {start, centre, end} below pi, so each arc is two halves about its centre on x = 0:
// outer centre (0, -306/14), radius 170/14; inner centre (0, -185/14), radius 193/14.
Point(101) = {-12, -20, 0}; Point(102) = {0, -34, 0}; Point(103) = {12, -20, 0}; Point(104) = {0, -27, 0};
Point(105) = {0, -306/14, 0}; Point(106) = {0, -185/14, 0};
Circle(101) = {101, 105, 102}; Circle(102) = {102, 105, 103};
Circle(103) = {103, 106, 104}; Circle(104) = {104, 106, 101};
Curve Loop(101) = {101, 102, 103, 104};
Plane Surface(4) = {101};
// ell
Point(111) = {24, -12, 0}; Point(112) = {36, -12, 0}; Point(113) = {36, -6, 0};
Point(114) = {30, -6, 0}; Point(115) = {30, 6, 0}; Point(116) = {24, 6, 0};
Line(111) = {111, 112}; Line(112) = {112, 113}; Line(113) = {113, 114};
Line(114) = {114, 115}; Line(115) = {115, 116}; Line(116) = {116, 111};
Curve Loop(111) = {111, 112, 113, 114, 115, 116};
Plane Surface(5) = {111};
// slot: a stadium from x = -32 to 2, y in [-3, -1]
Point(121) = {-32, -3, 0}; Point(122) = {2, -3, 0}; Point(123) = {2, -1, 0}; Point(124) = {-32, -1, 0};
Point(125) = {2, -2, 0}; Point(126) = {-32, -2, 0}; Point(127) = {3, -2, 0}; Point(128) = {-33, -2, 0};
Line(121) = {121, 122}; Circle(122) = {122, 125, 127}; Circle(123) = {127, 125, 123};
Line(124) = {123, 124}; Circle(125) = {124, 126, 128}; Circle(126) = {128, 126, 121};
Curve Loop(121) = {121, 122, 123, 124, 125, 126};
Plane Surface(6) = {121};
BooleanDifference(10) = { Surface{1}; Delete; }{ Surface{2, 3, 4, 5, 6}; Delete; };
