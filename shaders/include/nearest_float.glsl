// The float nearest to a double x >= 0, ties to even: the conversion the CPU does
// (static_cast<float>), whatever rounding the driver's double-to-float conversion uses
// (Vulkan leaves it to the implementation, and RTZ would move depths by one ulp).
#ifndef VKLOCO_NEAREST_FLOAT_GLSL
#define VKLOCO_NEAREST_FLOAT_GLSL

float nearest_float(double x) {
  uint bits = floatBitsToUint(float(x));
  uint best = bits;
  // A float and a double within a factor of two of it differ exactly (Sterbenz), so the
  // errors compare exactly.
  double best_error = abs(double(uintBitsToFloat(bits)) - x);
  for (int k = -1; k <= 1; k += 2) {
    if (k < 0 && bits == 0u) continue;
    uint candidate = uint(int(bits) + k);
    double error = abs(double(uintBitsToFloat(candidate)) - x);
    if (error < best_error || (error == best_error && (candidate & 1u) == 0u)) {
      best = candidate;
      best_error = error;
    }
  }
  return uintBitsToFloat(best);
}

#endif
