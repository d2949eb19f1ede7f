#version 120

uniform vec4 Globals[33];
varying vec3 v_TEXCOORD0;
varying vec4 v_TEXCOORD1;

void main()
{
    float _111 = clamp(dot(normalize(v_TEXCOORD0), Globals[31].xyz), 0.0, 1.0);
    gl_FragData[0] = vec4(_111, _111, _111, 1.0) + (v_TEXCOORD1 * 0.001000000047497451305389404296875);
}

