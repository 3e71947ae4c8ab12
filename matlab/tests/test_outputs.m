% Files the MEX writes next to others: two movie writers of one path.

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
