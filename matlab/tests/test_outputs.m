% Files the MEX writes next to others: two movie writers of one path, and h5write into files
% that already hold datasets and groups.

%!function n = names_in(folder)
%!  l = dir(folder);
%!  n = sort({l(~[l.isdir]).name});
%!endfunction

%!test  % two movie writers of one path: each encodes into a temporary of its own
%! b = volren_mex('backends');
%! if b.mp4
%!   folder = volren_test_dir();
%!   file = fullfile(folder, 'same.mp4');
%!   a = volren_mex('movieOpen', file, 16, 8, 24);
%!   c = volren_mex('movieOpen', file, 16, 8, 24);
%!   volren_mex('movieAdd', a, zeros(8, 16, 3));
%!   volren_mex('movieAdd', c, ones(8, 16, 3, 3));
%!   assert(volren_mex('movieClose', a), 1);
%!   assert(volren_mex('movieClose', c), 3);   % closed last: the file is this movie
%!   assert(names_in(folder), {'same.mp4'});
%! end

%!test  % a discarded writer leaves the other one's movie alone
%! b = volren_mex('backends');
%! if b.mp4
%!   folder = volren_test_dir();
%!   file = fullfile(folder, 'same.mp4');
%!   a = volren_mex('movieOpen', file, 16, 8, 24);
%!   c = volren_mex('movieOpen', file, 16, 8, 24);
%!   volren_mex('movieAdd', a, zeros(8, 16, 3, 2));
%!   volren_mex('movieAdd', c, ones(8, 16, 3));
%!   volren_mex('movieDiscard', c);
%!   assert(volren_mex('movieClose', a), 2);
%!   assert(names_in(folder), {'same.mp4'});
%! end

%!test  % h5write refuses to replace a group: the datasets in it stay
%! file = fullfile(volren_test_dir(), 'groups.h5');
%! volren_mex('h5write', file, '/g/a', single(ones(4, 3, 2)));
%! volren_mex('h5write', file, '/g/b', single(2 * ones(4, 3, 2)));
%! for mode = {{}, {'replace'}}
%!   try
%!     volren_mex('h5write', file, '/g', single(zeros(4, 3, 2)), [], mode{1}{:});
%!     error('the group /g was replaced');
%!   catch err
%!     assert(err.identifier, 'volren:invalidArgument');
%!     assert(~isempty(strfind(err.message, '"/g" is a group')), err.message);
%!   end
%! end
%! assert(sort(volren_mex('h5list', file)), {'/g/a'; '/g/b'});
%! assert(h5read(file, '/g/b'), single(2 * ones(4, 3, 2)));

%!test  % as MATLAB's h5write: values go into a dataset of the same size and class
%! file = fullfile(volren_test_dir(), 'into.h5');
%! volren_mex('h5write', file, '/v', single(ones(4, 3, 2)), [1 2 3]);
%! volren_mex('h5write', file, '/v', single(5 * ones(4, 3, 2)));
%! assert(h5read(file, '/v'), single(5 * ones(4, 3, 2)));
%! assert(h5readatt(file, '/v', 'element_size_um')', [3 2 1]);   % kept, stored z, y, x

%!test  % another size or class needs 'replace'
%! file = fullfile(volren_test_dir(), 'replace.h5');
%! volren_mex('h5write', file, '/v', single(ones(4, 3, 2)));
%! try
%!   volren_mex('h5write', file, '/v', single(ones(5, 5, 5)));
%!   error('a dataset of another size was replaced');
%! catch err
%!   assert(err.identifier, 'volren:invalidArgument');
%!   assert(~isempty(strfind(err.message, '"/v"')), err.message);
%! end
%! assert(h5read(file, '/v'), single(ones(4, 3, 2)));
%! volren_mex('h5write', file, '/v', uint8(7 * ones(5, 5, 5)), [], 'replace');
%! assert(h5read(file, '/v'), uint8(7 * ones(5, 5, 5)));

%!error id=volren:invalidArgument volren_mex('h5write', fullfile(tempdir(), 'x.h5'), '/v', single(1), [], 'overwrite')
