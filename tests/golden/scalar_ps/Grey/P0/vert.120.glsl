#version 120

uniform vec4 Globals[2];
attribute vec4 a_POSITION0;
attribute vec2 a_TEXCOORD0;
varying vec2 v_TEXCOORD0;

void main()
{
    vec4 _79 = a_POSITION0;
    vec2 _131 = Globals[1].xy * (vec2(1.0, 0.9921875) * _79.w) + _79.xy;
    vec4 _145 = _79;
    _145.x = _131.x;
    _145.y = _131.y;
    gl_Position = _145;
    v_TEXCOORD0 = a_TEXCOORD0 + Globals[0].xy;
    gl_Position.z = 2.0 * gl_Position.z - gl_Position.w;
}

