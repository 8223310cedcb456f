// The example shader of the ISL specification: diffuse lighting tinted by a uniform colour and scale.
surface shadertest(uniform color c = color(1, 0, 0, 1); uniform float f = .25)
{
  FB = diffuse();
  FB *= c * f;
  return FB;
}
