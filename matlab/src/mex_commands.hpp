// The commands of volren_mex, by the file that defines them; mex_main.cpp dispatches to them.
#pragma once

#include "mex_args.hpp"

namespace volren::mex {

// mex_main.cpp: volume identities and the build.
void cmd_new_id(const Call& c);
void cmd_forget(const Call& c);
void cmd_backends(const Call& c);

// mex_render.cpp: renderers and rendering.
void cmd_new(const Call& c);
void cmd_delete(const Call& c);
void cmd_render(const Call& c);
void cmd_check(const Call& c);
void cmd_mem_info(const Call& c);
void cmd_mem_clear(const Call& c);
void cmd_state(const Call& c);

// mex_scenes.cpp: scene files through the frames layer, SPEC §9 normalization.
void cmd_render_scene(const Call& c);
void cmd_render_scene_file(const Call& c);
void cmd_normalize(const Call& c);

// mex_volumes.cpp: volumes and tables computed by the library.
void cmd_resize(const Call& c);
void cmd_grad(const Call& c);
void cmd_hg(const Call& c);
void cmd_phantom(const Call& c);
void cmd_rotation(const Call& c);

// mex_files.cpp: HDF5 files and movies.
void cmd_h5read(const Call& c);
void cmd_h5readatt(const Call& c);
void cmd_h5list(const Call& c);
void cmd_h5write(const Call& c);
void cmd_movie_open(const Call& c);
void cmd_movie_add(const Call& c);
void cmd_movie_close(const Call& c);
void cmd_movie_discard(const Call& c);

}  // namespace volren::mex
