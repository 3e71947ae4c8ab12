% VolumeRender.renderSceneFile renders scene files through the library's frames layer, as the
% command line and C++ programs do. The case study (SPEC §13) in its small "preview" variant,
% frames 26-35 (the mask fade starts at frame 30), rendered here through the MEX and by
% volren_render_frames (tests/tools/render_frames.cpp, the C++ API: SceneFile and
% render_sequence; ctest names it in VOLREN_RENDER_FRAMES) is the same, bit for bit: colour
% finished per the scene's output (sequence normalization, sqrt, complement) and alpha.

%!function file = case_study()
%!  file = fullfile(fileparts(fileparts(fileparts(which('read_npy_image')))), 'examples', ...
%!                  'case_study.json');
%!endfunction

%!test
%! tool = getenv('VOLREN_RENDER_FRAMES');
%! assert(~isempty(tool), 'VOLREN_RENDER_FRAMES is not set (ctest sets it)');
%! [frames, alpha, info] = VolumeRender.renderSceneFile(case_study(), 'Variant', 'preview', ...
%!                                                      'Frames', [26 35], 'Backend', 'cpu');
%! assert(size(frames), [100 160 3 10]);
%! assert(size(alpha), [100 160 10]);
%! assert(class(frames), 'single');
%! assert([info.first, info.last, info.delivered], [26 35 10]);
%! assert(info.strategy, 'in_memory');
%! assert(info.variant, 'preview');
%! assert(~info.cancelled);
%! dir = volren_test_dir();
%! [status, out] = system(sprintf('"%s" "%s" preview 25 35 "%s" 2>&1', tool, case_study(), dir));
%! assert(status, 0, out);
%! for k = 1:10
%!   cpp = read_npy_image(fullfile(dir, sprintf('frame_%04d.npy', 24 + k)));
%!   assert(isequal(frames(:, :, :, k), cpp(:, :, 1:3)), sprintf('frame %d colour differs', 25 + k));
%!   assert(isequal(alpha(:, :, k), cpp(:, :, 4)), sprintf('frame %d alpha differs', 25 + k));
%! end
%! % Normalized over the frames rendered, then sqrt and complement: the brightest colour value
%! % of the ten frames becomes 0, the empty background 1.
%! assert(min(frames(:)), single(0));
%! assert(max(frames(:)), single(1));

%!test  % an output file instead of frames: a PNG sequence numbered by scene frame
%! dir = volren_test_dir();
%! info = VolumeRender.renderSceneFile(case_study(), 'Variant', 'preview', 'Frames', [3 4], ...
%!                                     'Backend', 'cpu', 'Output', fullfile(dir, 'f_%04d.png'));
%! assert(info.delivered, 2);
%! assert(exist(fullfile(dir, 'f_0002.png'), 'file') == 2);
%! assert(exist(fullfile(dir, 'f_0003.png'), 'file') == 2);
%! assert(exist(fullfile(dir, 'f_0001.png'), 'file') == 0);
%! img = imread(fullfile(dir, 'f_0002.png'));
%! assert(size(img), [100 160 3]);

%!test  % the variant 'none' applies none: the scene at its own size
%! [frames, alpha, info] = VolumeRender.renderSceneFile(case_study(), 'Variant', 'none', ...
%!                                                      'Frames', [1 1], 'Backend', 'cpu');
%! assert([size(frames, 1), size(frames, 2), size(frames, 3), size(frames, 4)], [250 400 3 1]);
%! assert(size(alpha), [250 400]);
%! assert(info.variant, 'none');

%!error <unknown option> VolumeRender.renderSceneFile('x.json', 'Colour', 1)
%!error <Frames must be> VolumeRender.renderSceneFile('x.json', 'Frames', 3)
%!error <Name.*value> VolumeRender.renderSceneFile('x.json', 'Frames')
%!error id=volren:io VolumeRender.renderSceneFile('/nonexistent/scene.json')
%!error id=volren:invalidArgument VolumeRender.renderSceneFile(case_study(), 'Variant', 'nope', 'Frames', [1 1])
%!error id=volren:invalidArgument VolumeRender.renderSceneFile(case_study(), 'Variant', 'preview', 'Frames', [5 300])
