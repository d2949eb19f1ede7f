#version 120

uniform sampler2D sourceSampler;

varying vec2 v_TEXCOORD0;

void main()
{
    gl_FragData[0] = texture2D(sourceSampler, v_TEXCOORD0);
}

