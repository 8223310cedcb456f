// Figure 3 of Peercy et al. 2000 (leaves): a distant light projecting moving leaf shadows. The figure
// elides parameters and statements with "..."; mpshade fills them in plausibly: the speed, phase,
// scale, rotation and amplitude parameters the body uses, and the second projection's factors, which
// mirror the first. Comma-separated formal parameters are the figure's older form.
distantlight leaves(uniform string map = "leaves",
                    uniform float speedx = .01, uniform float speedy = .013, uniform float speedz = .007,
                    uniform float phasex = 0, uniform float phasey = 1, uniform float phasez = 2,
                    uniform float sx = 2, uniform float sy = 3, uniform float rx = .3, uniform float ax = .2) {
  uniform float tx;
  uniform float ty;
  uniform float tz;
  tx = frame*speedx+phasex;
  ty = frame*speedy+phasey;
  tz = frame*speedz+phasez;
  FB = project(map,
               scale(sx,sx,sx)*
               rotate(0,0,1,rx)*
               translate(ax*sin(tx),0,0)*
               shadermatrix);
  FB *= project(map,
                scale(sy,sy,sy)*
                rotate(0,0,1,rx*2)*
                translate(ax*sin(ty),ax*cos(tz),0)*
                shadermatrix);
}
