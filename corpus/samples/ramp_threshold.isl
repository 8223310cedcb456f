// A varying conditional on a texture ramp: pixels with red above 0.5 turn white, the others black.
surface ramp_threshold(uniform float threshold = 0.5)
{
  FB = texture("ramp");
  if (FB[0] > threshold) {
    FB = color(1, 1, 1, 1);
  } else {
    FB = color(0, 0, 0, 1);
  }
}
