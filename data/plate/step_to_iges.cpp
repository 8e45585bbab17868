// Converts a STEP file to IGES with OpenCASCADE (STEPControl_Reader -> IGESControl_Writer), so that
// data/plate/plate.igs is written by a real CAD kernel. Built and run by data/plate/make_plate_igs.
#include <IGESControl_Controller.hxx>
#include <IGESControl_Writer.hxx>
#include <STEPControl_Reader.hxx>
#include <TopoDS_Shape.hxx>

#include <cstdio>

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: step_to_iges IN.step OUT.igs\n");
    return 2;
  }
  STEPControl_Reader reader;
  if (reader.ReadFile(argv[1]) != IFSelect_RetDone) {
    std::fprintf(stderr, "step_to_iges: cannot read %s\n", argv[1]);
    return 1;
  }
  reader.TransferRoots();
  const TopoDS_Shape shape = reader.OneShape();
  IGESControl_Controller::Init();
  IGESControl_Writer writer("MM", 0);  // 0: faces as trimmed surfaces (entities 144/142/126/100/110)
  writer.AddShape(shape);
  writer.ComputeModel();
  if (!writer.Write(argv[2])) {
    std::fprintf(stderr, "step_to_iges: cannot write %s\n", argv[2]);
    return 1;
  }
  return 0;
}
