// Depth prepass, opaque materials: depth only. No discard, so the depth test runs before the
// shader and a hidden fragment costs nothing beyond rasterization.
void main() {}
