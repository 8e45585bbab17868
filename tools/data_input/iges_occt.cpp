// The OpenCASCADE side of the IGES import, built as the module liboffsetmesh_iges.so that
// iges_import.cpp opens on the first IGES file (see iges_occt.hpp): reads the file, checks that the
// model is planar and hands back its edges with exact evaluators.

#include <BRepAdaptor_Curve.hxx>
#include <BRepBndLib.hxx>
#include <BRep_Tool.hxx>
#include <BinTools.hxx>
#include <Bnd_Box.hxx>
#include <IGESControl_Reader.hxx>
#include <Message.hxx>
#include <Message_Messenger.hxx>
#include <Message_PrinterOStream.hxx>
#include <Standard_Failure.hxx>
#include <TopExp.hxx>
#include <TopTools_IndexedMapOfShape.hxx>
#include <TopoDS.hxx>
#include <TopoDS_Edge.hxx>

#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <csignal>
#include <cstring>
#include <filesystem>
#include <memory>
#include <sstream>

#include "libcommon/error.hpp"
#include "tools/data_input/iges_occt.hpp"

namespace offsetmesh::data_input {

namespace {

const char* curve_type_name(GeomAbs_CurveType type) {
  switch (type) {
    case GeomAbs_Line: return "line";
    case GeomAbs_Circle: return "circular arc";
    case GeomAbs_Ellipse: return "elliptical arc";
    case GeomAbs_Hyperbola: return "hyperbolic arc";
    case GeomAbs_Parabola: return "parabolic arc";
    case GeomAbs_BezierCurve: return "Bezier curve";
    case GeomAbs_BSplineCurve: return "B-spline curve";
    default: return "curve";
  }
}

// Samples along each curve checked against the plane z = z0.
constexpr int planarity_samples = 16;

// Reads and transfers the IGES file in this process; InputError on what OCCT reports.
TopoDS_Shape read_iges_shape(const std::string& path) {
  TopoDS_Shape shape;
  try {
    IGESControl_Reader reader;
    if (reader.ReadFile(path.c_str()) != IFSelect_RetDone)
      throw InputError(path + ": OpenCASCADE cannot read this file as IGES");
    reader.TransferRoots();
    require(reader.NbShapes() > 0, path + ": the IGES file holds no curves or surfaces OpenCASCADE can transfer");
    shape = reader.OneShape();
  } catch (const Standard_Failure& failure) {
    throw InputError(path + ": OpenCASCADE failed reading the IGES file: " + failure.GetMessageString());
  }
  return shape;
}

// OCCT 7.6 crashes on some malformed IGES files (a SEGV in IGESGeom_BSplineCurve::Init, unbounded
// recursion through composite curves; found by fuzz/fuzz_iges), and those are signals, not
// Standard_Failure. So the read and transfer run in a child process, which sends the shape back
// through a pipe in OCCT's exact binary BRep format ('S' + shape) or an error message ('E' + text);
// a child killed by a signal becomes an InputError naming the file.
TopoDS_Shape read_iges_shape_isolated(const std::string& path) {
  int fds[2];
  if (::pipe(fds) != 0) return read_iges_shape(path);
  const pid_t child = ::fork();
  if (child < 0) {
    ::close(fds[0]);
    ::close(fds[1]);
    return read_iges_shape(path);
  }
  if (child == 0) {
    ::close(fds[0]);
    // A crash in OCCT ends the child by its signal, which the parent reports; no handler (a
    // sanitizer's, say) should turn it into something else.
    for (const int sig : {SIGSEGV, SIGBUS, SIGFPE, SIGILL, SIGABRT}) std::signal(sig, SIG_DFL);
    std::string payload;
    try {
      std::ostringstream out;
      BinTools::Write(read_iges_shape(path), out);
      payload = "S" + out.str();
    } catch (const std::exception& error) {
      payload = std::string("E") + error.what();
    } catch (const Standard_Failure& failure) {
      payload = std::string("E") + path + ": OpenCASCADE failed: " + failure.GetMessageString();
    }
    std::size_t sent = 0;
    while (sent < payload.size()) {
      const ssize_t n = ::write(fds[1], payload.data() + sent, payload.size() - sent);
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) ::_exit(3);
      sent += static_cast<std::size_t>(n);
    }
    ::close(fds[1]);
    ::_exit(0);
  }
  ::close(fds[1]);
  std::string payload;
  char buffer[1 << 16];
  for (;;) {
    const ssize_t n = ::read(fds[0], buffer, sizeof buffer);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;
    payload.append(buffer, static_cast<std::size_t>(n));
  }
  ::close(fds[0]);
  int status = 0;
  while (::waitpid(child, &status, 0) < 0 && errno == EINTR) {
  }
  if (WIFSIGNALED(status))
    throw InputError(path + ": OpenCASCADE crashed reading this IGES file (signal " + std::to_string(WTERMSIG(status)) +
                     ", " + ::strsignal(WTERMSIG(status)) + "); the file is malformed or uses entities OpenCASCADE cannot read");
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0 || payload.empty())
    throw InputError(path + ": OpenCASCADE's IGES reader ended without a result (exit " +
                     std::to_string(WIFEXITED(status) ? WEXITSTATUS(status) : -1) + ")");
  if (payload[0] == 'E') throw InputError(payload.substr(1));
  TopoDS_Shape shape;
  try {
    std::istringstream in(payload.substr(1));
    BinTools::Read(shape, in);
  } catch (const Standard_Failure& failure) {
    throw InputError(path + ": the shape OpenCASCADE read could not be passed back: " + failure.GetMessageString());
  }
  return shape;
}

void read_edges(const std::string& path, double relative_tolerance, IgesRead& result) {
  // OCCT's default printer writes progress to stdout, which carries data only; our errors say enough.
  Message::DefaultMessenger()->RemovePrinters(STANDARD_TYPE(Message_PrinterOStream));
  const TopoDS_Shape shape = read_iges_shape_isolated(path);
  Bnd_Box box;
  BRepBndLib::Add(shape, box);
  require(!box.IsVoid(), path + ": the IGES model is empty");
  double x0, y0, z0, x1, y1, z1;
  box.Get(x0, y0, z0, x1, y1, z1);
  const double diagonal = std::hypot(x1 - x0, y1 - y0);
  require(diagonal > 0, path + ": the IGES model has no extent in the x-y plane");
  const double tolerance = relative_tolerance * diagonal;
  result.tolerance = tolerance;

  TopTools_IndexedMapOfShape edges;
  TopExp::MapShapes(shape, TopAbs_EDGE, edges);
  double plane_z = 0;
  bool have_plane = false;
  for (int k = 1; k <= edges.Extent(); ++k) {
    const TopoDS_Edge edge = TopoDS::Edge(edges(k));
    if (BRep_Tool::Degenerated(edge)) continue;
    auto adaptor = std::make_shared<BRepAdaptor_Curve>(edge);
    const std::string name = "IGES edge " + std::to_string(k) + " (" + curve_type_name(adaptor->GetType()) + ")";
    const double t0 = adaptor->FirstParameter(), t1 = adaptor->LastParameter();
    for (int i = 0; i <= planarity_samples; ++i) {
      const double z = adaptor->Value(t0 + (t1 - t0) * i / planarity_samples).Z();
      if (!have_plane) {
        plane_z = z;
        have_plane = true;
      }
      if (std::fabs(z - plane_z) > tolerance * 1e3 + tolerance)
        throw InputError(path + ": " + name + " leaves the plane z = " + std::to_string(plane_z) + " (z = " +
                         std::to_string(z) + "): only planar geometry in a plane z = const can be meshed");
    }
    auto eval = [adaptor](double t) {
      const gp_Pnt p = adaptor->Value(t);
      return Vec2{p.X(), p.Y()};
    };
    result.edges.push_back({name, adaptor->GetType() == GeomAbs_Line, t0, t1, eval});
  }
}

}  // namespace

}  // namespace offsetmesh::data_input

extern "C" __attribute__((visibility("default"))) void offsetmesh_iges_read(const char* path, double relative_tolerance,
                                                                           offsetmesh::data_input::IgesRead* result) {
  using namespace offsetmesh::data_input;
  *result = IgesRead{};
  try {
    read_edges(path, relative_tolerance, *result);
  } catch (const std::exception& error) {
    *result = IgesRead{};
    result->error = error.what();
  } catch (const Standard_Failure& failure) {
    *result = IgesRead{};
    result->error = std::string(path) + ": OpenCASCADE failed: " + failure.GetMessageString();
  }
}
