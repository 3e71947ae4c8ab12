classdef LightSource
    % LightSource  A point light: position and RGB colour (a value class).
    %
    %   l = LightSource(position, color) with POSITION and COLOR each 1x3 (a 3x1
    %   is transposed); anything else is an error (volren:invalidArgument).
    %
    %   Position is given in the original toolbox's reversed order [z y x] (the
    %   order of the HDF5 element_size_um attribute, which its examples pass
    %   straight through): LightSource([0 15 -15], c) is the light at world
    %   x = -15, y = 15, z = 0. Color is [r g b] and multiplies the reflected
    %   light (values above 1 brighten).
    %
    %   Several lights are concatenated as in MATLAB: L = [l1, l2]. numel(L),
    %   L(k), L(end), L(2:3) and for-loops over 1:numel(L) work in MATLAB and in
    %   GNU Octave (which has no arrays of classdef values: LightSource stores
    %   the rows itself). L.Position and L.Color are then N x 3.
    %
    %   Example:
    %     render.LightSources = [LightSource([500, 1000, 550], [0, 1, 1]), ...
    %                            LightSource([0, 550, 90], [1, 0.5, 1])];
    %
    %   See also VolumeRender.

    properties (Dependent = true)
        % Position  [z y x] of the light in world coordinates (N x 3 for N lights).
        Position
        % Color  [r g b] of the light (N x 3 for N lights).
        Color
    end

    properties (Hidden = true, SetAccess = private)
        Positions = zeros(0, 3);
        Colors = zeros(0, 3);
    end

    methods
        function this = LightSource(position, color)
            % LightSource  Create a light from a 1x3 position ([z y x]) and a 1x3 colour.
            %   LightSource() with no arguments is an empty list of lights.
            if nargin == 0
                return;
            end
            if nargin ~= 2
                error('volren:invalidArgument', ...
                      'LightSource: expected LightSource(position, color), got %d arguments', ...
                      nargin);
            end
            this.Positions = LightSource.row3(position, 'position');
            this.Colors = LightSource.row3(color, 'color');
        end

        function v = get.Position(this)
            v = this.Positions;
        end

        function v = get.Color(this)
            v = this.Colors;
        end

        function this = set.Position(this, v)
            this.Positions = LightSource.rows3(v, size(this.Positions, 1), 'Position');
        end

        function this = set.Color(this, v)
            this.Colors = LightSource.rows3(v, size(this.Colors, 1), 'Color');
        end

        function c = horzcat(varargin)
            % horzcat  [l1, l2, ...]: one LightSource holding all the lights in order.
            c = LightSource();
            for k = 1:numel(varargin)
                v = varargin{k};
                if isempty(v) && isnumeric(v)
                    continue;
                end
                if ~isa(v, 'LightSource')
                    error('volren:invalidArgument', ...
                          'LightSource: cannot concatenate a %s with LightSources', class(v));
                end
                c.Positions = [c.Positions; v.Positions];
                c.Colors = [c.Colors; v.Colors];
            end
        end

        function c = vertcat(varargin)
            % vertcat  [l1; l2]: the same list as [l1, l2].
            c = horzcat(varargin{:});
        end

        function n = numel(this, varargin)
            % numel  Number of lights (numel(L, idx): how many L(idx) selects).
            n = size(this.Positions, 1);
            if nargin > 1
                idx = varargin{end};
                if ischar(idx) && strcmp(idx, ':')
                    return;
                elseif islogical(idx)
                    n = nnz(idx);
                else
                    n = numel(idx);
                end
            end
        end

        function n = length(this)
            % length  Number of lights.
            n = size(this.Positions, 1);
        end

        function t = isempty(this)
            % isempty  True when the list holds no light.
            t = size(this.Positions, 1) == 0;
        end

        function s = size(this, dim)
            % size  [1 N] for N lights.
            s = [1, size(this.Positions, 1)];
            if nargin > 1
                if dim <= 2
                    s = s(dim);
                else
                    s = 1;
                end
            end
        end

        function e = end(this, k, n)
            % end  Last index (the number of lights).
            e = size(this.Positions, 1);
        end

        function varargout = subsref(this, s)
            % subsref  L(k) selects lights; L.Position, L.Color read them.
            switch s(1).type
                case '()'
                    if numel(s(1).subs) == 2 && isequal(s(1).subs{1}, 1)
                        idx = s(1).subs{2};
                    elseif numel(s(1).subs) == 1
                        idx = s(1).subs{1};
                    else
                        error('volren:invalidArgument', 'LightSource: use L(k) to select lights');
                    end
                    r = LightSource();
                    r.Positions = this.Positions(idx, :);
                    r.Colors = this.Colors(idx, :);
                otherwise
                    r = builtin('subsref', this, s(1));
            end
            if numel(s) > 1
                r = subsref(r, s(2:end));
            end
            varargout = {r};
        end

        function this = subsasgn(this, s, v)
            % subsasgn  L(k) = light, L(k).Color = c, L.Position = p.
            switch s(1).type
                case '()'
                    idx = s(1).subs{end};
                    if numel(s) == 1
                        if ~isa(v, 'LightSource') || numel(v) ~= 1
                            error('volren:invalidArgument', ...
                                  'LightSource: L(k) = x needs a single LightSource x');
                        end
                        this.Positions(idx, :) = v.Positions;
                        this.Colors(idx, :) = v.Colors;
                    else
                        one = subsref(this, s(1));
                        one = subsasgn(one, s(2:end), v);
                        this.Positions(idx, :) = one.Positions;
                        this.Colors(idx, :) = one.Colors;
                    end
                otherwise
                    this = builtin('subsasgn', this, s, v);
            end
        end

        function t = eq(a, b)
            % eq  True when both hold the same lights.
            t = isa(a, 'LightSource') && isa(b, 'LightSource') ...
                && isequal(a.Positions, b.Positions) && isequal(a.Colors, b.Colors);
        end

        function t = ne(a, b)
            t = ~eq(a, b);
        end

        function disp(this)
            n = size(this.Positions, 1);
            if n == 0
                fprintf('  LightSource list with no lights\n');
            end
            for k = 1:n
                fprintf('  LightSource: Position [z y x] = [%g %g %g], Color = [%g %g %g]\n', ...
                        this.Positions(k, :), this.Colors(k, :));
            end
        end

        function display(this)
            fprintf('%s =\n\n', inputname(1));
            disp(this);
            fprintf('\n');
        end
    end

    methods (Static, Hidden = true)
        function v = row3(v, name)
            if ~isnumeric(v) || ~isreal(v) || ~(isequal(size(v), [1 3]) || isequal(size(v), [3 1]))
                error('volren:invalidArgument', ...
                      'LightSource: %s must be a real 1x3 (or 3x1) vector, got a %s %s', name, ...
                      mat2str(size(v)), class(v));
            end
            v = double(v(:)');
            if any(~isfinite(v))
                error('volren:invalidArgument', 'LightSource: %s must be finite', name);
            end
        end

        function v = rows3(v, n, name)
            if n <= 1
                v = LightSource.row3(v, name);
                return;
            end
            if ~isnumeric(v) || ~isreal(v) || ~isequal(size(v), [n 3]) || any(~isfinite(v(:)))
                error('volren:invalidArgument', ...
                      'LightSource: %s of %d lights must be a finite %dx3 matrix', name, n, n);
            end
            v = double(v);
        end
    end
end
