# pipeline/: the asset build step (import, subdivide, parameterize, bake, quantize) and the
# Monte Carlo reference. May use Embree, OpenSubdiv and OpenEXR.
