#version 120

uniform vec4 Globals[2];
attribute vec3 a_POSITION0;
attribute vec2 a_TEXCOORD0;
varying vec2 v_TEXCOORD0;

void main()
{
    vec4 _151 = vec4(a_POSITION0, 1.0);
    vec2 _137 = Globals[1].xy * vec2(1.0, 0.9921875) + _151.xy;
    vec4 _177 = _151;
    _177.x = _137.x;
    _177.y = _137.y;
    gl_Position = _177;
    v_TEXCOORD0 = a_TEXCOORD0 + Globals[0].xy;
    gl_Position.z = 2.0 * gl_Position.z - gl_Position.w;
}

