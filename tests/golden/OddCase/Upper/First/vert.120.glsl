#version 120

uniform vec4 Globals[5];
attribute vec4 a_POSITION0;
attribute vec2 a_TEXCOORD0;
varying vec2 v_TEXCOORD0;

void main()
{
    vec4 _145 = a_POSITION0 * mat4(Globals[0], Globals[1], Globals[2], Globals[3]);
    vec2 _132 = Globals[4].xy * (vec2(1.0, 0.9921875) * _145.w) + _145.xy;
    vec4 _168 = _145;
    _168.x = _132.x;
    _168.y = _132.y;
    gl_Position = _168;
    v_TEXCOORD0 = a_TEXCOORD0;
    gl_Position.z = 2.0 * gl_Position.z - gl_Position.w;
}

