#version 120

uniform sampler2D baseSampler;

varying vec4 v_COLOR0;
varying vec2 v_TEXCOORD0;

void main()
{
    vec4 _102 = texture2D(baseSampler, v_TEXCOORD0);
    gl_FragData[0] = mix(v_COLOR0, _102, vec4(_102.w));
}

