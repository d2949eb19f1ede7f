#version 120

uniform sampler2D baseSampler;

varying vec4 v_COLOR0;
varying vec2 v_TEXCOORD0;

void main()
{
    gl_FragData[0] = texture2D(baseSampler, v_TEXCOORD0) * v_COLOR0;
}

