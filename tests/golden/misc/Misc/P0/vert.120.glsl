#version 120

uniform vec4 Globals[12];
attribute vec4 a_POSITION0;
attribute vec3 a_NORMAL0;
attribute vec2 a_TEXCOORD0;
varying vec3 v_TEXCOORD0;
varying vec2 v_TEXCOORD1;
ivec2 gridSize;

void main()
{
    gridSize = ivec2(Globals[6].xy);
    vec4 _204 = a_POSITION0 * mat4(Globals[0], Globals[1], Globals[2], Globals[3]);
    vec2 _189 = Globals[11].xy * (vec2(1.0, 0.9921875) * _204.w) + _204.xy;
    vec4 _242 = _204;
    _242.x = _189.x;
    _242.y = _189.y;
    gl_Position = _242;
    v_TEXCOORD0 = a_NORMAL0;
    v_TEXCOORD1 = a_TEXCOORD0 * vec2(gridSize);
    gl_Position.z = 2.0 * gl_Position.z - gl_Position.w;
}

