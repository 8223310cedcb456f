// The smallest useful shader: one geometry pass that writes a constant colour.
surface constant()
{
  FB = color(0.25, 0.5, 0.75, 1);
}
