#version 120

uniform vec4 Globals[7];
attribute vec4 a_POSITION0;
attribute vec2 a_TEXCOORD0;
varying vec2 v_TEXCOORD0;

void main()
{
    vec4 _151 = a_POSITION0 * mat4(Globals[0], Globals[1], Globals[2], Globals[3]);
    vec2 _137 = Globals[6].xy * (vec2(1.0, 0.9921875) * _151.w) + _151.xy;
    vec4 _184 = _151;
    _184.x = _137.x;
    _184.y = _137.y;
    gl_Position = _184;
    v_TEXCOORD0 = a_TEXCOORD0;
    gl_Position.z = 2.0 * gl_Position.z - gl_Position.w;
}

