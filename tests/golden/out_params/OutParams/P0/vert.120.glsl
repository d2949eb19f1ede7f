#version 120

uniform vec4 Globals[6];
attribute vec4 a_POSITION0;
attribute vec3 a_NORMAL0;
varying vec3 v_TEXCOORD0;
varying vec4 v_COLOR0;

void main()
{
    vec4 _170 = a_POSITION0 * mat4(Globals[0], Globals[1], Globals[2], Globals[3]);
    vec2 _156 = Globals[5].xy * (vec2(1.0, 0.9921875) * _170.w) + _170.xy;
    vec4 _182 = _170;
    _182.x = _156.x;
    _182.y = _156.y;
    gl_Position = _182;
    v_TEXCOORD0 = a_NORMAL0;
    v_COLOR0 = clamp(vec4((a_NORMAL0 * 0.5) + vec3(0.5), 1.0), vec4(0.0), vec4(1.0));
    gl_Position.z = 2.0 * gl_Position.z - gl_Position.w;
}

