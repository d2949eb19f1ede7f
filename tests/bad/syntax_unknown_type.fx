// fxc has no 'vec4'.
vec4 tint;
