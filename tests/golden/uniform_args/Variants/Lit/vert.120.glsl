#version 120

vec3 _201;

uniform vec4 Globals[6];
attribute vec4 a_POSITION0;
attribute vec3 a_NORMAL0;
varying vec3 v_TEXCOORD0;

void main()
{
    vec4 _167 = a_POSITION0 * mat4(Globals[0], Globals[1], Globals[2], Globals[3]);
    vec2 _147 = Globals[5].xy * (vec2(1.0, 0.9921875) * _167.w) + _167.xy;
    vec4 _194 = _167;
    _194.x = _147.x;
    _194.y = _147.y;
    gl_Position = _194;
    v_TEXCOORD0 = vec3(a_NORMAL0.x, a_NORMAL0.y, a_NORMAL0.z);
    gl_Position.z = 2.0 * gl_Position.z - gl_Position.w;
}

