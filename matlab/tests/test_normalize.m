% normalizeImage and normalizeSequence (SPEC §9), against values worked out by hand.

%!test  % m >= 0: img / M
%! img = cat(3, [0 1; 2 4], [1 1; 1 1], [0 0; 0 2]);
%! n = VolumeRender.normalizeImage(img);
%! assert(n, img / 4, 1e-15);
%! assert(class(n), 'double');

%!test  % m < 0: (img - m) / (M - m)
%! img = cat(3, [-2 0; 2 6], zeros(2), ones(2));
%! n = VolumeRender.normalizeImage(img);
%! assert(n, (img + 2) / 8, 1e-15);
%! assert(min(n(:)), 0);
%! assert(max(n(:)), 1);

%!test  % M == m gives zeros, never NaN
%! assert(VolumeRender.normalizeImage(ones(2, 2, 3) * 3), zeros(2, 2, 3));
%! assert(VolumeRender.normalizeImage(zeros(2, 2, 3)), zeros(2, 2, 3));

%!test  % explicit range
%! img = cat(3, [1 2], [3 4], [5 6]);
%! assert(VolumeRender.normalizeImage(img, 0, 10), img / 10, 1e-15);
%! assert(VolumeRender.normalizeImage(img, -2, 8), (img + 2) / 10, 1e-15);

%!test  % single stays single; integer images become double
%! s = VolumeRender.normalizeImage(single(cat(3, [1 2], [3 4], [0 8])));
%! assert(class(s), 'single');
%! assert(s, single(cat(3, [1 2], [3 4], [0 8]) / 8));
%! u = VolumeRender.normalizeImage(uint8(cat(3, [0 50], [100 200], [0 0])));
%! assert(class(u), 'double');
%! assert(u(1, 2, 2), 1);

%!test  % a sequence is normalized as a whole: a fade stays a fade
%! seq = zeros(2, 2, 3, 3);
%! seq(:, :, :, 1) = 4;
%! seq(:, :, :, 2) = 2;
%! seq(:, :, :, 3) = 1;
%! n = VolumeRender.normalizeSequence(seq);
%! assert(size(n), size(seq));
%! assert(squeeze(n(1, 1, 1, :))', [1 0.5 0.25], 1e-15);

%!test  % with negative values over the whole sequence
%! seq = reshape(-3:20, [2 2 3 2]);
%! n = VolumeRender.normalizeSequence(seq);
%! assert(n, (seq + 3) / 23, 1e-15);

%!test  % frame by frame normalizeImage with the sequence's range gives the same
%! seq = rand(3, 4, 3, 5) - 0.2;
%! n = VolumeRender.normalizeSequence(seq);
%! m = min(seq(:)); M = max(seq(:));
%! for k = 1:5
%!   assert(n(:, :, :, k), VolumeRender.normalizeImage(seq(:, :, :, k), m, M), 1e-15);
%! end

%!error id=volren:invalidArgument VolumeRender.normalizeImage('abc')
%!error id=volren:invalidArgument VolumeRender.normalizeImage(zeros(2, 2, 3, 2))
%!error id=volren:invalidArgument VolumeRender.normalizeImage([])
%!error id=volren:invalidArgument VolumeRender.normalizeImage([1i 2])
%!error id=volren:invalidArgument VolumeRender.normalizeImage(ones(2, 2, 3), NaN, 1)
%!error id=volren:invalidArgument VolumeRender.normalizeSequence({1})
%!error id=volren:invalidArgument VolumeRender.normalizeSequence(zeros(2, 2, 3, 2, 2))
