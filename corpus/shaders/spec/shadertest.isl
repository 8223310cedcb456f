// The example shader of the ISL specification (section XI), exactly as printed there.
surface shadertest(
  uniform color c = color(1,0,0,1);
  uniform float f = .25)
{
  FB = diffuse();
  FB *= c*f;
  return FB;
}
