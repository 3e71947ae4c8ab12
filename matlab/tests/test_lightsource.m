% Tests of LightSource: construction, the [z y x] order it stores as given, concatenation
% and indexing of several lights (Octave has no arrays of classdef values).

%!test
%! l = LightSource([1 2 3], [0.5 0.25 1]);
%! assert(l.Position, [1 2 3]);
%! assert(l.Color, [0.5 0.25 1]);
%! assert(numel(l), 1);
%! assert(isempty(l), false);

%!test  % 3x1 inputs are transposed
%! l = LightSource([1; 2; 3], [4; 5; 6]);
%! assert(l.Position, [1 2 3]);
%! assert(l.Color, [4 5 6]);

%!error id=volren:invalidArgument LightSource([1 2], [1 1 1])
%!error id=volren:invalidArgument LightSource([1 2 3], [1 1 1 1])
%!error id=volren:invalidArgument LightSource(ones(3), [1 1 1])
%!error id=volren:invalidArgument LightSource('abc', [1 1 1])
%!error id=volren:invalidArgument LightSource([1 2 3], [1i 1 1])
%!error id=volren:invalidArgument LightSource([1 NaN 3], [1 1 1])
%!error id=volren:invalidArgument LightSource([1 2 3])
%!error id=volren:invalidArgument l = LightSource([1 2 3], [1 1 1]); l.Color = [1 2];

%!test  % properties can be changed with the same rules
%! l = LightSource([1 2 3], [1 1 1]);
%! l.Color = [0; 1; 0];
%! assert(l.Color, [0 1 0]);
%! l.Position = [7 8 9];
%! assert(l.Position, [7 8 9]);

%!test  % concatenation and indexing
%! a = LightSource([1 2 3], [1 0 0]);
%! b = LightSource([4 5 6], [0 1 0]);
%! c = LightSource([7 8 9], [0 0 1]);
%! L = [a, b];
%! assert(isa(L, 'LightSource'));
%! assert(numel(L), 2);
%! assert(length(L), 2);
%! assert(size(L), [1 2]);
%! assert(L(1).Position, [1 2 3]);
%! assert(L(2).Color, [0 1 0]);
%! assert(L(end).Position, [4 5 6]);
%! L3 = [L, c];
%! assert(numel(L3), 3);
%! assert(L3(2:3).Position, [4 5 6; 7 8 9]);
%! assert(L3.Color, eye(3));
%! assert(numel([a; b]), 2);
%! n = 0;
%! for k = 1:numel(L3)
%!   n = n + L3(k).Position(1);
%! end
%! assert(n, 12);

%!test  % indexed assignment
%! L = [LightSource([1 2 3], [1 0 0]), LightSource([4 5 6], [0 1 0])];
%! L(2).Color = [1 1 1];
%! assert(L(2).Color, [1 1 1]);
%! assert(L(1).Color, [1 0 0]);
%! L(1) = LightSource([0 0 0], [2 2 2]);
%! assert(L(1).Position, [0 0 0]);
%! assert(numel(L), 2);

%!test  % the empty list
%! e = LightSource();
%! assert(isempty(e));
%! assert(numel(e), 0);
%! assert(numel([e, LightSource([1 2 3], [1 1 1])]), 1);

%!test  % a value class: copies are independent
%! a = LightSource([1 2 3], [1 1 1]);
%! b = a;
%! b.Color = [0 0 0];
%! assert(a.Color, [1 1 1]);

%!test
%! assert(LightSource([1 2 3], [1 1 1]) == LightSource([1 2 3], [1 1 1]));
%! assert(LightSource([1 2 3], [1 1 1]) ~= LightSource([1 2 3], [1 1 0]));

%!error [LightSource([1 2 3], [1 1 1]), 5]   % Octave replaces horzcat's error by its own
