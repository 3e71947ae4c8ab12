classdef StereoRenderMode
    % StereoRenderMode  How VolumeRender combines the two eyes of a stereo render.
    %
    %   StereoRenderMode.RedCyan             - red-cyan anaglyph: red from the left
    %                                          eye, green and blue from the right (W x H)
    %   StereoRenderMode.LeftRightHorizontal - side by side: left | right (2W x H)
    %
    %   The members compare with == and ~=, work in switch statements and as
    %   property values, in MATLAB and in GNU Octave (which has no enumeration
    %   blocks: each member is a static method returning an instance).
    %
    %   Example:
    %     render.StereoOutput = StereoRenderMode.RedCyan;
    %     render.CameraXOffset = 0.06;
    %     switch render.StereoOutput
    %       case StereoRenderMode.RedCyan, disp('anaglyph');
    %     end
    %
    %   See also VolumeRender.

    properties (SetAccess = private)
        % Name  'RedCyan' or 'LeftRightHorizontal'.
        Name = 'RedCyan';
    end

    methods (Access = private)
        function this = StereoRenderMode(name)
            this.Name = name;
        end
    end

    methods (Static)
        function m = RedCyan()
            % RedCyan  Red-cyan anaglyph (W x H x 3).
            m = StereoRenderMode('RedCyan');
        end

        function m = LeftRightHorizontal()
            % LeftRightHorizontal  Left and right eye side by side (H x 2W x 3).
            m = StereoRenderMode('LeftRightHorizontal');
        end
    end

    methods
        function t = eq(a, b)
            % eq  a == b: same member (a member also equals its name as text).
            t = strcmp(StereoRenderMode.nameOf(a), StereoRenderMode.nameOf(b));
        end

        function t = ne(a, b)
            t = ~eq(a, b);
        end

        function s = char(this)
            % char  The member's name.
            s = this.Name;
        end

        function disp(this)
            fprintf('  StereoRenderMode.%s\n', this.Name);
        end
    end

    methods (Static, Hidden = true)
        function n = nameOf(x)
            if isa(x, 'StereoRenderMode')
                n = x.Name;
            elseif ischar(x)
                n = x;
            else
                n = '';
            end
        end
    end
end
