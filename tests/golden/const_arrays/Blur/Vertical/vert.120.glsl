#version 120

uniform vec4 Globals[2];
attribute vec4 a_POSITION0;
attribute vec2 a_TEXCOORD0;
varying vec2 v_TEXCOORD0;

void main()
{
    vec4 _81 = a_POSITION0;
    vec2 _151 = Globals[1].xy * (vec2(1.0, 0.9921875) * _81.w) + _81.xy;
    vec4 _162 = _81;
    _162.x = _151.x;
    _162.y = _151.y;
    gl_Position = _162;
    v_TEXCOORD0 = a_TEXCOORD0;
    gl_Position.z = 2.0 * gl_Position.z - gl_Position.w;
}

