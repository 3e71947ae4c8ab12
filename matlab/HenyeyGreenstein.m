function table = HenyeyGreenstein(n, g)
    % HenyeyGreenstein  Illumination lookup table of the Henyey-Greenstein phase function.
    %
    %   T = HenyeyGreenstein(n) returns an n x n x n single array for
    %   VolumeRender.VolumeIllumination = Volume(T), with asymmetry g = 0.8.
    %   T = HenyeyGreenstein(n, g) uses the given g in (-1, 1).
    %
    %   The layout and angles are the original toolbox's (SPEC §7): for a, b, c
    %   in 0..n-1, alpha = a*pi/n, beta = b*pi/n, gamma = c*pi/n, and
    %   T(b+1, a+1, c+1) = (1/4pi) (1-g^2) / (1 + g^2 - 2g cos(theta))^(3/2)
    %   with cos(theta) = Rx(gamma)*[sin(alpha) 0 cos(alpha)]' . [sin(beta) 0 cos(beta)]'.
    %   The renderer looks it up at (alpha, beta, gamma) / pi.
    %
    %   n must be an integer >= 2; g outside (-1, 1) is an error
    %   (volren:invalidArgument): at |g| = 1 the phase function is a delta
    %   function, which the table would hold as zeros.
    %
    %   Example:
    %     render.VolumeIllumination = Volume(HenyeyGreenstein(64));
    %
    %   See also VolumeRender, Volume.
    if nargin < 1
        error('volren:invalidArgument', 'HenyeyGreenstein: n is missing');
    end
    if nargin < 2
        g = 0.8;
    end
    if ~isnumeric(n) || ~isscalar(n) || ~isreal(n) || ~isfinite(n) || n ~= round(n)
        error('volren:invalidArgument', 'HenyeyGreenstein: n must be an integer >= 2');
    end
    if ~isnumeric(g) || ~isscalar(g) || ~isreal(g) || isnan(g)
        error('volren:invalidArgument', 'HenyeyGreenstein: g must be a real scalar in (-1, 1)');
    end
    table = volren_mex('hg', double(n), double(g));
end
