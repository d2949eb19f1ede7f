#version 120

uniform vec4 Globals[7];
attribute vec4 a_POSITION0;
attribute vec2 a_TEXCOORD0;
varying vec2 v_TEXCOORD0;

void main()
{
    vec4 _144 = a_POSITION0 * mat4(Globals[0], Globals[1], Globals[2], Globals[3]);
    vec2 _131 = Globals[6].xy * (vec2(1.0, 0.9921875) * _144.w) + _144.xy;
    vec4 _168 = _144;
    _168.x = _131.x;
    _168.y = _131.y;
    gl_Position = _168;
    v_TEXCOORD0 = a_TEXCOORD0 * 4.0;
    gl_Position.z = 2.0 * gl_Position.z - gl_Position.w;
}

