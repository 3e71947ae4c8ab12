// volren_render_frames SCENE VARIANT FIRST LAST OUTDIR: frames [FIRST, LAST) of a scene file,
// rendered on the CPU through the C++ API (SceneFile, render_sequence into an ImageSink) and
// written as OUTDIR/frame_NNNN.npy (float32 RGBA, finished per the scene's "output"). The
// MATLAB toolbox's tests compare these, bit for bit, with the frames its MEX file renders.
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <iostream>
#include <string>

#include "volren/frames.hpp"
#include "volren/io.hpp"
#include "volren/scene.hpp"

int main(int argc, char** argv) {
  if (argc != 6) {
    std::cerr << "usage: volren_render_frames SCENE VARIANT FIRST LAST OUTDIR\n";
    return 2;
  }
  try {
    const volren::SceneFile file = volren::SceneFile::load(argv[1]);
    const volren::Scene scene = file.scene(argv[2]);
    volren::RendererOptions options;
    options.backend = volren::Backend::cpu;
    volren::Renderer renderer(options);
    volren::SequenceOptions sequence;
    sequence.first = std::atoi(argv[3]);
    sequence.last = std::atoi(argv[4]);
    volren::ImageSink sink;
    (void)volren::render_sequence(renderer, scene, sink, sequence);
    const std::filesystem::path dir = argv[5];
    for (std::size_t i = 0; i < sink.frames.size(); ++i) {
      char name[32];
      std::snprintf(name, sizeof name, "frame_%04d.npy", sink.numbers[i]);
      volren::write_npy(dir / name, sink.frames[i]);
    }
  } catch (const std::exception& e) {
    std::cerr << "volren_render_frames: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
