#version 120

uniform vec4 Globals[9];
attribute vec4 a_POSITION0;
attribute vec2 a_TEXCOORD0;
varying vec2 v_TEXCOORD0;
varying float v_TEXCOORD1;

void main()
{
    vec4 _170 = a_POSITION0 * mat4(Globals[0], Globals[1], Globals[2], Globals[3]);
    vec2 _159 = Globals[8].xy * (vec2(1.0, 0.9921875) * _170.w) + _170.xy;
    vec4 _182 = _170;
    _182.x = _159.x;
    _182.y = _159.y;
    gl_Position = _182;
    v_TEXCOORD0 = a_TEXCOORD0;
    v_TEXCOORD1 = exp((-Globals[5].x) * _170.z);
    gl_Position.z = 2.0 * gl_Position.z - gl_Position.w;
}

