#version 120

uniform vec4 Globals[5];
attribute vec4 a_POSITION0;
attribute vec4 a_TEXCOORD1;
attribute vec4 a_TEXCOORD2;
attribute vec4 a_TEXCOORD3;
attribute vec4 a_TEXCOORD4;
varying vec3 v_TEXCOORD3;
varying vec3 v_TEXCOORD4;
varying vec3 v_TEXCOORD5;
varying vec2 v_TEXCOORD0;

void main()
{
    vec4 _231 = (mat4(a_TEXCOORD1, a_TEXCOORD2, a_TEXCOORD3, a_TEXCOORD4) * a_POSITION0) * mat4(Globals[0], Globals[1], Globals[2], Globals[3]);
    vec2 _206 = Globals[4].xy * (vec2(1.0, 0.9921875) * _231.w) + _231.xy;
    vec4 _297 = _231;
    _297.x = _206.x;
    _297.y = _206.y;
    gl_Position = _297;
    v_TEXCOORD3 = a_TEXCOORD1.xyz;
    v_TEXCOORD4 = a_TEXCOORD2.xyz;
    v_TEXCOORD5 = a_TEXCOORD3.xyz;
    v_TEXCOORD0 = a_POSITION0.xy;
    gl_Position.z = 2.0 * gl_Position.z - gl_Position.w;
}

