#version 120

uniform vec4 Globals[7];
varying vec2 v_TEXCOORD0;

void main()
{
    float _119 = ((v_TEXCOORD0.x + v_TEXCOORD0.y) * (v_TEXCOORD0.x + v_TEXCOORD0.y)) * Globals[5].x;
    vec4 _128 = mix(Globals[4], vec4(_119, _119, _119, 1.0), vec4(0.25));
    _128.w = 1.0;
    gl_FragData[0] = _128;
}

