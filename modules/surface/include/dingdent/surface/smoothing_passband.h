#pragma once
// What umbrella-Laplacian smoothing does to a deformation of a given diameter, so a chain can
// smooth a scan's noise without flattening the smallest deformation the operator asked for.
//
// Taubin (1995) reads the umbrella operator as a filter: a surface wave of graph frequency k
// (an eigenvalue of I - W, 0 = flat, up to about 1.4 on a triangulated sheet) is scaled per
// iteration by (1 - lambda k) for the plain Laplacian and (1 - lambda k)(1 - mu k) for Taubin's
// pair. A cosine bell of diameter D is one period of a wave of length D; on a mesh whose
// vertices see their neighbours at the mean edge e in every direction, that wave's frequency is
// k = 1 - J0(2 pi e / D) (the mean of cos(2 pi e cos(theta) / D) over the directions theta).
// An approximation (a bell is a spread of wave lengths around D, mesh edges are not all e), but
// it tells the cases apart: at 10 samples across the bell (e = D / 10) k is 0.10 and Taubin's
// default pair keeps it whole; at 2.5 samples across (a 10 mm ding scanned at 4 mm) k is 1.05
// and five iterations leave a fifth of its height.
namespace dingdent::surface {

// Graph frequency of a wave of length `wavelength_mm` on a mesh of mean edge `mean_edge_mm`.
double umbrellaFrequency(double wavelength_mm, double mean_edge_mm);

// Height a bell of diameter `diameter_mm` keeps after `iterations` (1 = untouched; Taubin's pass
// band can give slightly more than 1). `mu` is ignored when `taubin` is false.
double smoothingGain(bool taubin, double lambda, double mu, int iterations, double diameter_mm, double mean_edge_mm);

// The most iterations, at most `iterations`, after which such a bell keeps at least `min_gain`
// of its height (0 when even one iteration takes more).
int iterationsKeeping(double min_gain, bool taubin, double lambda, double mu, int iterations, double diameter_mm,
                      double mean_edge_mm);

}  // namespace dingdent::surface
