% The replacements of h5read, h5readatt, VideoWriter, immovie, implay and imcomplement that the
% toolbox puts on the path where Octave lacks them (volren_setup, run by the folder's PKG_ADD).

%!test  % they are on the path (in MATLAB the built-in ones would be)
%! for name = {'h5read', 'h5readatt', 'VideoWriter', 'immovie', 'implay', 'imcomplement'}
%!   assert(exist(name{1}) ~= 0, name{1});
%! end

%!test  % h5read of a file written by Octave's own HDF5 code: dims come out [nx ny nz]
%! folder = volren_test_dir();
%! file = fullfile(folder, 'octave.h5');
%! x = single(reshape(1:60, [5 4 3]));
%! y = uint8(reshape(1:24, [2 3 4]));
%! w = uint16(reshape(1:6, [3 2]));
%! save('-hdf5', file, 'x', 'y', 'w');
%! assert(h5read(file, '/x/value'), x);
%! assert(h5read(file, '/y/value'), y);
%! assert(h5read(file, '/w/value'), w);

%!warning id=volren:hdf5Conversion  % other types become single, with a warning
%! file = fullfile(volren_test_dir(), 'double.h5');
%! z = reshape(0.5:1:11.5, [3 2 2]);
%! save('-hdf5', file, 'z');
%! assert(h5read(file, '/z/value'), single(z));

%!test  % a block: start (1-based), count (Inf = to the end), stride
%! file = fullfile(volren_test_dir(), 'block.h5');
%! x = single(reshape(1:60, [5 4 3]));
%! save('-hdf5', file, 'x');
%! assert(h5read(file, '/x/value', [2 1 3], [3 Inf 1]), x(2:4, :, 3));
%! assert(h5read(file, '/x/value', [1 1 1], [3 2 2], [2 3 2]), x(1:2:5, 1:3:4, 1:2:3));

%!test  % the phantom file of the CLI (or the MEX): datasets, values and element_size_um [z y x]
%! file = fullfile(volren_test_dir(), 'phantom.h5');
%! write_phantom_h5(file, [20 12 10]);
%! [anatomy, expression, spacing] = volren_mex('phantom', [20 12 10], 1);
%! assert(h5read(file, '/anatomy/average_brain'), anatomy);
%! assert(h5read(file, '/expression/3A10'), expression);
%! s = h5readatt(file, '/anatomy/average_brain', 'element_size_um');
%! assert(size(s), [3 1]);
%! assert(s', fliplr(spacing), 1e-6);   % stored z, y, x
%! names = volren_mex('h5list', file);
%! assert(any(strcmp(names, '/anatomy/average_brain')));
%! assert(any(strcmp(names, '/expression/3A10')));

%!error id=volren:io h5read(fullfile(tempdir(), 'does-not-exist.h5'), '/x')
%!error id=volren:io h5readatt(fullfile(tempdir(), 'does-not-exist.h5'), '/x', 'a')
%!error id=volren:invalidArgument h5read('only-one-argument.h5')
%!error <no/such/dataset>
%! file = fullfile(volren_test_dir(), 'x.h5');
%! x = single(1:3);
%! save('-hdf5', file, 'x');
%! h5read(file, '/no/such/dataset');

%!test  % immovie: a struct array of frames
%! seq = rand(4, 6, 3, 5);
%! mov = immovie(seq);
%! assert(size(mov), [1 5]);
%! assert(mov(3).cdata, seq(:, :, :, 3));
%! assert(isempty(mov(1).colormap));
%! idx = immovie(uint8(cat(4, [0 1; 1 0], [1 1; 0 0])), [1 0 0; 0 0 1]);
%! assert(idx(1).cdata(:, :, 3), [0 1; 1 0]);

%!warning id=volren:noDisplay  % implay without a display only warns
%! if ~have_window_system()
%!   implay(immovie(rand(4, 6, 3, 2)), 10);
%! else
%!   warning('volren:noDisplay', 'a display is present; implay would open a window');
%! end

%!function n = dir_names(d)
%!  l = dir(fullfile(d, '*.png'));
%!  n = {l.name};
%!endfunction

%!test  % VideoWriter 'PNG' (numbered frames): the files hold the frames
%! folder = volren_test_dir();
%! v = VideoWriter(fullfile(folder, 'frame_%02d.png'), 'PNG');
%! open(v);
%! frames = zeros(6, 8, 3, 3);
%! frames(:, :, 1, 1) = 1;
%! frames(:, :, 2, 2) = 0.5;
%! frames(2, 3, 3, 3) = 1;
%! writeVideo(v, frames);
%! close(v);
%! assert(v.FrameCount, 3);
%! files = sort({dir_names(folder){:}});
%! assert(numel(files), 3);
%! for k = 1:3
%!   got = imread(fullfile(folder, files{k}));
%!   if islogical(got)                 % Octave's imread reports 0/255 images as logical
%!     got = uint8(got) * 255;
%!   end
%!   assert(size(got), [6 8 3]);
%!   assert(got, uint8(round(frames(:, :, :, k) * 255)));
%! end

%!test  % VideoWriter 'MPEG-4' writes name.mp4 when closed; frames from immovie work too
%! b = volren_mex('backends');
%! if b.mp4
%!   folder = volren_test_dir();
%!   v = VideoWriter(fullfile(folder, 'movie'), 'MPEG-4');
%!   v.FrameRate = 15;
%!   v.Quality = 100;
%!   assert(v.Filename, 'movie.mp4');
%!   open(v);
%!   writeVideo(v, rand(16, 24, 3, 4));
%!   writeVideo(v, immovie(rand(16, 24, 3, 2)));
%!   writeVideo(v, uint8(255 * rand(16, 24, 3)));
%!   assert(~exist(fullfile(folder, 'movie.mp4'), 'file'));   % appears only when closed
%!   close(v);
%!   assert(v.FrameCount, 7);
%!   assert(abs(v.Duration - 7 / 15) < 1e-12);
%!   info = dir(fullfile(folder, 'movie.mp4'));
%!   assert(numel(info), 1);
%!   assert(info.bytes > 0);
%! end

%!error id=volren:unsupported VideoWriter('x.avi', 'Motion JPEG AVI')
%!error id=volren:invalidArgument VideoWriter('x', 'NoSuchProfile')
%!error id=volren:invalidArgument v = VideoWriter(fullfile(tempdir(), 'a'), 'MPEG-4'); writeVideo(v, rand(4, 4, 3));
%!error id=volren:invalidArgument v = VideoWriter(fullfile(tempdir(), 'a'), 'MPEG-4'); open(v); v.FrameRate = 3;
%!error id=volren:invalidArgument v = VideoWriter(fullfile(tempdir(), 'a'), 'MPEG-4'); v.Quality = 101;
%!error id=volren:invalidArgument
%! v = VideoWriter(fullfile(volren_test_dir(), 'a'), 'PNG');
%! open(v);
%! writeVideo(v, rand(4, 4, 3));
%! writeVideo(v, rand(5, 4, 3));
%!error id=volren:io v = VideoWriter(fullfile(tempdir(), 'no-such-folder-volren', 'a'), 'MPEG-4'); open(v);

%!test  % imcomplement as documented for the Image Processing Toolbox's: each class's complement
%! assert(imcomplement(single([0 0.25 1])), single([1 0.75 0]));
%! assert(class(imcomplement(single(0.5))), 'single');
%! assert(imcomplement([0.2; 1.5]), [0.8; -0.5], 1e-15);         % double: 1 - x, not clamped
%! assert(imcomplement(uint8([0 10 255])), uint8([255 245 0]));   % unsigned: intmax - x
%! assert(imcomplement(uint16([0 1000 65535])), uint16([65535 64535 0]));
%! assert(imcomplement(int8([-128 0 127])), int8([127 -1 -128]));  % signed: min <-> max
%! assert(imcomplement(int16([-32768 5])), int16([32767 -6]));
%! assert(imcomplement(logical([1 0; 0 1])), logical([0 1; 1 0]));
%! x = rand(5, 4, 3, 2);                                           % any size: a sequence
%! y = imcomplement(x);
%! assert(size(y), size(x));
%! assert(y + x, ones(size(x)), 1e-15);

%!test  % the toolbox's own refuses what is not an image
%! if ~isempty(strfind(which('imcomplement'), fullfile('compat', 'imcomplement')))
%!   for bad = {'abc', 1 + 2i, {1}}
%!     try
%!       imcomplement(bad{1});
%!       error('test:noError', 'imcomplement accepted a %s', class(bad{1}));
%!     catch err
%!       assert(err.identifier, 'volren:invalidArgument');
%!     end
%!   end
%! end
