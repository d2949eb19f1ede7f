#version 120

uniform vec4 Globals[6];
attribute vec4 a_POSITION0;
attribute vec3 a_NORMAL0;
attribute vec2 a_TEXCOORD0;
varying vec2 v_TEXCOORD0;
varying vec3 v_TEXCOORD1;
varying vec3 v_TEXCOORD2;

void main()
{
    vec4 _201 = a_POSITION0 * mat4(Globals[0], Globals[1], Globals[2], Globals[3]);
    vec2 _183 = Globals[5].xy * (vec2(1.0, 0.9921875) * _201.w) + _201.xy;
    vec4 _262 = _201;
    _262.x = _183.x;
    _262.y = _183.y;
    gl_Position = _262;
    v_TEXCOORD0 = a_TEXCOORD0;
    v_TEXCOORD1 = a_NORMAL0;
    v_TEXCOORD2 = a_POSITION0.xyz - Globals[4].xyz;
    gl_Position.z = 2.0 * gl_Position.z - gl_Position.w;
}

